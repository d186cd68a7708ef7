"""Training success rate at equal env steps, per run (mean of the iterations within 60 k steps of
each mark; one number per seed). Run from the repository root:
    .venv/bin/python docs/results/cpu_s14/training_sr.py [--marks 1,2,3] [LABEL=METRICS_JSONL_GZ ...]
(marks in millions of env steps per seed; runs given on the command line replace the list below).
Each run's rate is against its own training movers (the adversary, or the scripted train patterns
for vanilla RL), so compare GraspARL variants with each other, not with vanilla RL."""

import gzip
import json
import sys

import numpy as np

RUNS = {
    "OGAR seed 2 (s12)": "docs/results/cpu_s12/grasparl_seed2/metrics.jsonl.gz",
    "OGAR open_or_holding seed 2 (s13)": "docs/results/cpu_s13/grasparl_seed2_open_or_holding/metrics.jsonl.gz",
    "OGAR parts seed 2 (s13)": "docs/results/cpu_s13/grasparl_seed2_parts/metrics.jsonl.gz",
    "no_cc seed 2 (s13)": "docs/results/cpu_s13/no_cc_seed2/metrics.jsonl.gz",
    "OGAR open_pads seeds 0/1/2 (s14)": "docs/results/cpu_s14/grasparl_open_pads/metrics.jsonl.gz",
    "OGAR gentle_pads seeds 0/1/2 (s16)": "docs/results/cpu_s16/grasparl_gentle_pads_3m/metrics.jsonl.gz",
    "vanilla RL seed 2 (s12)": "docs/results/cpu_s12/vanilla_rl_seed2/metrics.jsonl.gz",
    "vanilla RL seeds 0/1/2 (s15)": "docs/results/cpu_s15/vanilla_rl_3m/metrics.jsonl.gz",
}
MARKS = [0.25e6, 0.5e6, 0.75e6, 1e6, 1.5e6, 2e6, 2.5e6, 3e6]
args = sys.argv[1:]
if args[:1] == ["--marks"]:
    MARKS = [float(m) * 1e6 for m in args[1].split(",")]
    args = args[2:]
if args:
    RUNS = dict(a.split("=", 1) for a in args)

print("| run | " + " | ".join(f"{m / 1e6:g} M" for m in MARKS) + " |")
print("| --- |" + " ---: |" * len(MARKS))
for name, path in RUNS.items():
    lines = [json.loads(line) for line in gzip.open(path, "rt")]
    lines = [d for d in lines if "success_rate" in d]
    row = []
    for m in MARKS:
        near = [d for d in lines if abs(d["env_steps"] - m) < 0.06e6]
        sr = np.array([np.atleast_1d(d["success_rate"]) for d in near]).mean(0) if near else []
        row.append(" / ".join(f"{x:.2f}" for x in sr) or "-")
    print(f"| {name} | " + " | ".join(row) + " |")
