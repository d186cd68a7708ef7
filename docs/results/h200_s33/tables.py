"""The tables of this folder's README from results.csv.gz (the full protocol, 48 units): SR
(Wilson 95 %) per method at speed ratios <= 0.5, above and over all speeds, fall-offs, per
pattern and per object, and on the tomato soup can against the other five objects. Run from
the repository root: python3 docs/results/h200_s33/tables.py > docs/results/h200_s33/tables.md"""

import csv
import gzip
import math

HERE = "docs/results/h200_s33"
PATTERNS = ("arc", "oval", "random_waypoint", "random_action")
METHODS = ("ukf_cp", "dgrma", "vanilla_rl_lowrate", "grasparl_open_pads")
rows = list(csv.DictReader(gzip.open(f"{HERE}/results.csv.gz", "rt")))
by = {m: [r for r in rows if r["method"] == m] for m in METHODS}


def sr(sel: list, ci: bool = False) -> str:
    n, k = len(sel), sum(r["success"] == "true" for r in sel)
    if not n:
        return "-"
    p, z = k / n, 1.96
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return f"{p:.3f} ({c - h:.3f}-{c + h:.3f})" if ci else f"{p:.3f}"


def fell(sel: list) -> str:
    return f"{sum(r['fell'] == 'true' for r in sel) / len(sel):.3f}"


def low(e: list) -> list:
    return [r for r in e if float(r["speed_hi"]) <= 0.5 + 1e-9]


def high(e: list) -> list:
    return [r for r in e if float(r["speed_hi"]) > 0.5 + 1e-9]


print(f"{len(rows)} episodes; 36,000 per method (4 patterns x 10 speed intervals x 6 objects x 3 seeds x 50)\n")
print("| method | SR, speed <= 0.5 (95 % CI) | SR > 0.5 | all speeds | fell off at <= 0.5 |")
print("| --- | ---: | ---: | ---: | ---: |")
for m in METHODS:
    e = by[m]
    print(f"| {m} | {sr(low(e), True)} | {sr(high(e))} | {sr(e)} | {fell(low(e))} |")
for name, part in (("<= 0.5", low), ("> 0.5", high)):
    print(f"\nSR per test pattern, speed {name}\n")
    print("| method | " + " | ".join(PATTERNS) + " |")
    print("| --- |" + " ---: |" * len(PATTERNS))
    for m in METHODS:
        e = part(by[m])
        print(f"| {m} | " + " | ".join(sr([r for r in e if r["pattern"] == p]) for p in PATTERNS) + " |")
objects = sorted({r["object"] for r in rows})
print("\nSR per object, speed <= 0.5\n")
print("| method | " + " | ".join(objects) + " |")
print("| --- |" + " ---: |" * len(objects))
for m in METHODS:
    e = low(by[m])
    print(f"| {m} | " + " | ".join(sr([r for r in e if r["object"] == o]) for o in objects) + " |")
print("\nThe tomato soup can (the capsule can of these runs, before session 32's pad spheres), speed <= 0.5\n")
print("| method | SR, can | fell off, can | SR, the other five | fell off, the other five |")
print("| --- | ---: | ---: | ---: | ---: |")
for m in METHODS:
    e = low(by[m])
    can = [r for r in e if r["object"] == "tomato_soup_can"]
    rest = [r for r in e if r["object"] != "tomato_soup_can"]
    print(f"| {m} | {sr(can)} | {fell(can)} | {sr(rest)} | {fell(rest)} |")
