"""The tables of this folder's README from s29.tgz (the units gpu_s29.sh finished on the H200):
SR (Wilson 95 %) per method on the units every compared method finished, at speed ratios <= 0.5
and above, per pattern and per object, and the same policies on native physics (session 28's
CPU run at 50 episodes per slot, speed ratios <= 0.5). Run from the repository root:
python3 docs/results/h200_s31/tables.py > docs/results/h200_s31/tables.md"""

import csv
import gzip
import io
import math
import tarfile
from collections import defaultdict

HERE = "docs/results/h200_s31"
PATTERNS = ("arc", "oval", "random_waypoint", "random_action")

with tarfile.open(f"{HERE}/s29.tgz") as tar:
    rows = [r for m in tar.getmembers() if m.name.endswith(".csv") and "/units/" in m.name
            for r in csv.DictReader(io.TextIOWrapper(tar.extractfile(m)))]
native = list(csv.DictReader(gzip.open("docs/results/cpu_s28/results.csv.gz", "rt")))
units = defaultdict(set)
for r in rows:
    units[r["method"]].add((r["seed"], r["pattern"]))


def sr(sel: list, ci: bool = True) -> str:
    n, k = len(sel), sum(r["success"] == "true" for r in sel)
    if not n:
        return "-"
    p, z = k / n, 1.96
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return f"{p:.3f} ({c - h:.3f}-{c + h:.3f})" if ci else f"{p:.3f}"


def low(e: list) -> list:
    return [r for r in e if float(r["speed_hi"]) <= 0.5 + 1e-9]


def table(title: str, methods: list, on: set, with_native: bool = False) -> None:
    print(f"### {title}\n")
    print("units (training seed, pattern): " + ", ".join(f"{s}/{p}" for s, p in sorted(on)) + "\n")
    print("| method | episodes | SR <= 0.5 | SR > 0.5 | all speeds | fell off, <= 0.5 | "
          + " | ".join(f"{p} <= 0.5 / > 0.5" for p in PATTERNS) + " |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |" + " ---: |" * len(PATTERNS))
    sets = [(m, "MJX, H200", [r for r in rows if r["method"] == m and (r["seed"], r["pattern"]) in on])
            for m in methods]
    if with_native:
        sets += [(m, "native, CPU (session 28)", [r for r in native if r["method"] == m and (r["seed"], r["pattern"]) in on])
                 for m in methods if any(r["method"] == m for r in native)]
    for m, phys, e in sets:
        lo, hi = low(e), [r for r in e if float(r["speed_hi"]) > 0.5 + 1e-9]
        fell = sum(r["fell"] == "true" for r in lo) / max(1, len(lo))
        per = [f"{sr(low([r for r in e if r['pattern'] == p]), False)} / {sr([r for r in hi if r['pattern'] == p], False)}"
               for p in PATTERNS]
        print(f"| {m} ({phys}) | {len(e)} | {sr(lo)} | {sr(hi)} | {sr(e) if hi else '-'} | {fell:.3f} | " + " | ".join(per) + " |")
    print()
    objects = list(dict.fromkeys(r["object"] for r in rows))
    print("SR at speed ratios <= 0.5 per object:\n")
    print("| method | " + " | ".join(o.replace("_", " ") for o in objects) + " |")
    print("| --- |" + " ---: |" * len(objects))
    for m, phys, e in sets:
        print(f"| {m} ({phys}) | " + " | ".join(sr(low([r for r in e if r["object"] == o]), False) for o in objects) + " |")
    print()


print("# Session 31: the full protocol's finished units on the H200 (`python3 docs/results/h200_s31/tables.py`)\n")
print("Units finished per method (of 12: three training seeds × four patterns): "
      + ", ".join(f"{m} {len(u)}" for m, u in units.items()) + "\n")
both = units["grasparl_open_pads"] & units["vanilla_rl_lowrate"]
table("GraspARL against vanilla RL, on the units both finished", ["grasparl_open_pads", "vanilla_rl_lowrate", "ukf_cp"], both, True)
table("GraspARL against UKF+CP, three seeds", ["grasparl_open_pads", "ukf_cp"], units["ukf_cp"], True)
table("All four methods, on DGRMA's one unit", ["grasparl_open_pads", "vanilla_rl_lowrate", "ukf_cp", "dgrma"], units["dgrma"])
