"""The paired-physics table of this folder's README: the same robots (session 49's GPU-trained
residual GraspARL and vanilla RL 70 / 30, ../gpu_s48/, seeds 0-2) on the same episodes (`fidelity.sh`:
four test patterns, speed <= 0.5, 5 episodes per slot) with three physics: native MuJoCo, MJX at
the contact cap of 6 (today's default) and MJX at 16; per object, success rate (fell off, other
misses). First, per object, the stored full-grid evaluations that point at the drill and the cube
(six GPU seeds per method, ../gpu_s48/eval and ../gpu_s49/eval; the CPU's residual and vanilla RL),
and the GPU runs' finetuning-phase training statistics. Run from the repository root:
python3 docs/results/cpu_s52/tables.py [TAG] (default drillcube)"""

import csv
import gzip
import json
import statistics
import sys

PHYSICS = (("native", "native MuJoCo"), ("mjx_c6", "MJX, cap 6"), ("mjx_c16", "MJX, cap 16"))
METHODS = (("gpu_grasparl_residual", "GraspARL residual"), ("gpu_vanilla_rl_7030", "vanilla RL 70 / 30"))


OBJECTS = ("power_drill", "rubiks_cube", "potted_meat_can", "tomato_soup_can", "sugar_box", "mustard_bottle")
STORED = (("GPU residual, 6 seeds", (("docs/results/gpu_s48/eval", "gpu_grasparl_residual"),
                                     ("docs/results/gpu_s49/eval", "gpu_grasparl_residual_s345"))),
          ("GPU vanilla RL 70 / 30, 6 seeds", (("docs/results/gpu_s48/eval", "gpu_vanilla_rl_7030_s49"),
                                               ("docs/results/gpu_s49/eval", "gpu_vanilla_rl_7030_s345"))),
          ("CPU residual (session 48)", (("docs/results/cpu_s48/eval", "grasparl_residual"),)),
          ("CPU vanilla RL (session 41)", (("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s41"),)))
TRAINING = ("docs/results/gpu_s48/training/grasparl_residual", "docs/results/gpu_s49/training/grasparl_residual_s345",
            "docs/results/gpu_s48/training/vanilla_rl_7030", "docs/results/gpu_s49/training/vanilla_rl_7030_s345")


def stored_per_object() -> None:
    """Success rate (fell off, timed out: shares of the episodes) per object at speed <= 0.5."""
    print("| object | " + " | ".join(label for label, _ in STORED) + " |")
    print("| --- |" + " ---: |" * len(STORED))
    rows = {label: [r for folder, m in parts for r in csv.DictReader(gzip.open(f"{folder}/results.csv.gz", "rt"))
                    if r["method"] == m and float(r["speed_hi"]) <= 0.5 + 1e-9] for label, parts in STORED}
    for o in OBJECTS:
        cells = []
        for label, _ in STORED:
            x = [r for r in rows[label] if r["object"] == o]
            ok = sum(r["success"] == "true" for r in x) / len(x)
            fell = sum(r["fell"] == "true" for r in x) / len(x)
            cells.append(f"{ok:.3f} ({fell:.3f}, {1 - ok - fell:.3f})")
        print(f"| {o} | " + " | ".join(cells) + " |")


def training() -> None:
    """Mean success and fall rate over each GPU run's finetuning iterations (three seeds)."""
    print("| run | finetuning success | fall rate |")
    print("| --- | ---: | ---: |")
    for d in TRAINING:
        ft = [json.loads(line) for line in open(f"{d}/metrics.jsonl")]
        ft = [x for x in ft if x.get("phase") == "finetune" and "success_rate" in x]
        sr = statistics.mean(statistics.mean(x["success_rate"]) for x in ft)
        fall = statistics.mean(statistics.mean(x["fall_rate"]) for x in ft)
        print(f"| {d.split('/', 2)[2]} | {sr:.3f} | {fall:.3f} |")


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
    stored_per_object()
    print()
    training()
    print()
    main(sys.argv[1] if len(sys.argv) > 1 else "drillcube")
