"""The paired-physics table of this folder's README: the same robots (session 49's GPU-trained
residual GraspARL and vanilla RL 70 / 30, ../gpu_s48/, seeds 0-2) on the same episodes (`fidelity.sh`:
four test patterns, speed <= 0.5, 5 episodes per slot) with three physics: native MuJoCo, MJX at
the contact cap of 6 (today's default) and MJX at 16; per object, success rate (fell off, other
misses). Run from the repository root: python3 docs/results/cpu_s52/tables.py [TAG] (default drillcube)"""

import csv
import gzip
import sys

PHYSICS = (("native", "native MuJoCo"), ("mjx_c6", "MJX, cap 6"), ("mjx_c16", "MJX, cap 16"))
METHODS = (("gpu_grasparl_residual", "GraspARL residual"), ("gpu_vanilla_rl_7030", "vanilla RL 70 / 30"))


def cell(rows: list) -> str:
    ok = sum(r["success"] == "true" for r in rows)
    fell = sum(r["fell"] == "true" for r in rows)
    return f"{ok / len(rows):.3f} ({fell}, {len(rows) - ok - fell})" if rows else "-"


def main(tag: str) -> None:
    data = {p: list(csv.DictReader(gzip.open(f"docs/results/cpu_s52/fid_{tag}_{p}/results.csv.gz", "rt")))
            for p, _ in PHYSICS}
    objs = sorted({r["object"] for rows in data.values() for r in rows})
    print("| robots | object | " + " | ".join(label for _, label in PHYSICS) + " |")
    print("| --- | --- |" + " ---: |" * len(PHYSICS))
    for m, mlabel in METHODS:
        for o in objs + ["all"]:
            cells = [cell([r for r in data[p] if r["method"] == m and o in ("all", r["object"])]) for p, _ in PHYSICS]
            print(f"| {mlabel} | {o} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "drillcube")
