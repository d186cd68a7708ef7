"""The tables of this folder's README from eval_3seeds/results.csv: SR (Wilson 95 %) per method
over all speeds, at speed ratios <= 0.5 and above, per seed, and per object. Run from the
repository root: .venv/bin/python docs/results/cpu_s14/tables.py [RESULTS_CSV ...]

Several files (of evaluations with the same run seed, so the same episodes) are read as one;
METHODS=a,b and SEEDS=0,1 in the environment keep only those methods and training seeds, so
that runs with fewer seeds compare on the same episodes (session 30)."""

import csv
import gzip
import math
import os
import sys
from collections import defaultdict

paths = sys.argv[1:] or ["docs/results/cpu_s14/eval_3seeds/results.csv.gz"]
rows = [r for path in paths for r in csv.DictReader((gzip.open if path.endswith(".gz") else open)(path, "rt"))]
keep = {k: set(os.environ[k].split(",")) for k in ("METHODS", "SEEDS") if os.environ.get(k)}
rows = [r for r in rows if r["method"] in keep.get("METHODS", {r["method"]})
        and r["seed"] in keep.get("SEEDS", {r["seed"]})]
methods = list(dict.fromkeys(r["method"] for r in rows))
objects = list(dict.fromkeys(r["object"] for r in rows))


def sr(sel: list) -> str:
    n, k = len(sel), sum(r["success"] == "true" for r in sel)
    if not n:
        return "-"
    p, z = k / n, 1.96
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return f"{p:.3f} ({c - h:.2f}-{c + h:.2f})"


by = defaultdict(list)
for r in rows:
    by[r["method"]].append(r)
seeds = sorted({r["seed"] for r in rows})
print("| method | episodes | SR, all speeds | speed <= 0.5 | speed > 0.5 | " + " | ".join(f"seed {s}" for s in seeds) + " | mean length | with a collision | fell off |")
print("| --- | ---: | ---: | ---: | ---: |" + " ---: |" * (len(seeds) + 3))
for m in methods:
    e = by[m]
    lo = [r for r in e if float(r["speed_hi"]) <= 0.5 + 1e-9]
    hi = [r for r in e if float(r["speed_hi"]) > 0.5 + 1e-9]
    per_seed = [sr([r for r in e if r["seed"] == s]).split(" ")[0] for s in seeds]
    ael = sum(int(r["length"]) for r in e) / len(e)
    frac = lambda col: sum(r[col] == "true" for r in e) / len(e)
    print(f"| {m} | {len(e)} | {sr(e)} | {sr(lo)} | {sr(hi)} | " + " | ".join(per_seed)
          + f" | {ael:.1f} | {frac('collided'):.2f} | {frac('fell'):.2f} |")
print()
print("| method | " + " | ".join(o.replace("_", " ") for o in objects) + " |")
print("| --- |" + " ---: |" * len(objects))
for m in methods:
    print(f"| {m} | " + " | ".join(sr([r for r in by[m] if r["object"] == o]).split(" ")[0] for o in objects) + " |")
print()
print("drill per seed: " + "; ".join(
    f"{m} " + "/".join(sr([r for r in by[m] if r["object"] == "power_drill" and r["seed"] == s]).split(" ")[0]
                       for s in seeds) for m in methods))
print()
his = sorted({r["speed_hi"] for r in rows}, key=float)
print("| speed ratio <= | " + " | ".join(f"{float(h):g}" for h in his) + " |")
print("| --- |" + " ---: |" * len(his))
for m in methods:
    print(f"| {m} | " + " | ".join(sr([r for r in by[m] if r["speed_hi"] == h]).split(" ")[0][:4] for h in his) + " |")
print()
# since session 16: how the episodes end, in and above the training speed range
print("| method | fell off, speed <= 0.5 | fell off, > 0.5 | with a collision, <= 0.5 | with a collision, > 0.5 |")
print("| --- | ---: | ---: | ---: | ---: |")
for m in methods:
    parts = [[r for r in by[m] if (float(r["speed_hi"]) <= 0.5 + 1e-9) == low] for low in (True, False)]
    frac = lambda sel, col: f"{sum(r[col] == 'true' for r in sel) / max(len(sel), 1):.3f}"
    print(f"| {m} | {frac(parts[0], 'fell')} | {frac(parts[1], 'fell')} | {frac(parts[0], 'collided')} | {frac(parts[1], 'collided')} |")
