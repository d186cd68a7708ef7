"""Session 37's table: each run's protocol result (session 15's, seed 0) beside its training
success rate at equal env steps.
usage: python3 docs/results/cpu_s37/tables.py   (from the repository root)"""
import csv
import gzip
import json
import math
import pathlib

HERE = pathlib.Path(__file__).parent
RUNS = [  # label, run folder (config.toml, metrics.jsonl.gz), evaluation results
    ("batch 256, unroll 32, 4 minibatches (the CPU runs' setting)", "vanilla_b256"),
    ("batch 1024, unroll 32, 16 minibatches (the GPU runs' setting)", "vanilla_b1024"),
    ("batch 1024, unroll 16, 8 minibatches", "vanilla_b1024_u16"),
    ("batch 1024, unroll 8, 4 minibatches", "vanilla_b1024_u8"),
]


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return c - h, c + h


def train_sr(run: pathlib.Path, at: float) -> float:
    with gzip.open(run / "metrics.jsonl.gz", "rt") as f:
        rows = [json.loads(line) for line in f]
    near = [sum(r["success_rate"]) / len(r["success_rate"]) for r in rows
            if "success_rate" in r and abs(r.get("env_steps", -1e9) - at) < 0.1e6]
    return sum(near) / len(near)


print("| run | iterations (training phase, 1.8 M) | train SR at 1.0 M | at 1.8 M | SR, speed ≤ 0.5 (95 % CI) | SR > 0.5 | fell off at ≤ 0.5 |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
for label, name in RUNS:
    run = HERE / name
    ev = run / "eval" / "results.csv.gz"
    if not ev.is_file():
        continue
    with gzip.open(ev, "rt") as f:
        rows = list(csv.DictReader(f))
    lo = [r for r in rows if float(r["speed_hi"]) <= 0.5 + 1e-9]
    hi = [r for r in rows if float(r["speed_hi"]) > 0.5 + 1e-9]
    k = sum(r["success"] == "true" for r in lo)
    a, b = wilson(k, len(lo))
    its = max(json.loads(l).get("iteration", 0) for l in gzip.open(run / "metrics.jsonl.gz", "rt"))
    print(f"| {label} | {its} | {train_sr(run, 1.0e6):.3f} | {train_sr(run, 1.8e6):.3f} | "
          f"**{k / len(lo):.3f}** ({a:.2f}-{b:.2f}) | {sum(r['success'] == 'true' for r in hi) / len(hi):.3f} | "
          f"{sum(r['fell'] == 'true' for r in lo) / len(lo):.3f} |")
