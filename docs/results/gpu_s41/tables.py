"""The tables of this folder's README: session 41's GPU-trained robots (eval/) beside session 38's
(docs/results/gpu_s38/eval) and the CPU-trained robots of the same protocol and episodes (session
15's: 5 episodes per slot, three seeds, run seed 0, native physics), then each robot's success
rate per object and seed and its misses (fall-offs, time-outs) at speed ratios <= 0.5, then what
touched the object before each fall (misses.jsonl, from misses.py). Run from the repository root:
python3 docs/results/gpu_s41/tables.py"""

import collections
import csv
import gzip
import importlib.util
import json

_spec = importlib.util.spec_from_file_location("gpu_s33_tables", "docs/results/gpu_s33/tables.py")
gpu_s33 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s33)

S41 = "docs/results/gpu_s41/eval"
S38 = "docs/results/gpu_s38/eval"
SOURCES = ((S41, "gpu_vanilla_rl_9010", "vanilla RL, H100 (MJX), 2.7 M + 0.3 M at 1e-4"),
           (S41, "gpu_vanilla_rl_7030", "vanilla RL, H100 (MJX), 2.1 M + 0.9 M at 1e-4"),
           (S41, "gpu_grasparl_parts_7030", "GraspARL `open_pads`, R_b on parts, H100 (MJX), 2.1 M + 0.9 M finetuning"),
           (S38, "gpu_vanilla_rl", "vanilla RL, H200 (MJX, session 38's 6 / 8 physics), 2.7 M + 0.3 M"),
           (S38, "gpu_grasparl_open_pads", "GraspARL `open_pads`, H200 (MJX, session 38's 6 / 8 physics), 2.7 M + 0.3 M"))
OBJECTS = ("potted_meat_can", "rubiks_cube", "tomato_soup_can", "sugar_box", "mustard_bottle", "power_drill")


def per_object(sources: tuple) -> None:
    """Success rate per object (mean of the seeds, then each seed) and misses at <= 0.5."""
    print("| robot | " + " | ".join(OBJECTS) + " | fell off | timed out |")
    print("| --- |" + " ---: |" * (len(OBJECTS) + 2))
    for folder, method, label in sources:
        rows = [r for r in csv.DictReader(gzip.open(f"{folder}/results.csv.gz", "rt"))
                if r["method"] == method and float(r["speed_hi"]) <= 0.5 + 1e-9]
        cells = []
        for o in OBJECTS:
            by_seed = collections.defaultdict(list)
            for r in rows:
                if r["object"] == o:
                    by_seed[r["seed"]].append(r["success"] == "true")
            seeds = " / ".join(f"{sum(v) / len(v):.2f}" for _, v in sorted(by_seed.items()))
            n = sum(len(v) for v in by_seed.values())
            cells.append(f"{sum(sum(v) for v in by_seed.values()) / n:.3f} ({seeds})")
        fell = sum(r["fell"] == "true" for r in rows)
        timed_out = sum(r["success"] != "true" and r["fell"] != "true" for r in rows)
        print(f"| {label} | " + " | ".join(cells) + f" | {fell} | {timed_out} |")


def falls(path: str = "docs/results/gpu_s41/misses.jsonl") -> None:
    """misses.jsonl summed per run folder (three seeds, six objects, 192 episodes each)."""
    runs: dict = collections.defaultdict(collections.Counter)
    closed: dict = collections.defaultdict(list)
    for line in open(path):
        r = json.loads(line)
        c = runs[r["policy"].split("/")[-3]]
        c["episodes"] += r["episodes"]
        c["success"] += round(r["success"] * r["episodes"])
        c["fell"] += r["fell"]
        c.update(r["falls_touched_by"])
        c["timeouts"] += r["timeouts"]
        if r["timeouts"]:
            closed[r["policy"].split("/")[-3]].append((r["timeouts"], r["timeout_in_box"], r["timeout_closed"]))
    print("| run | episodes | SR | fell off | ... open pads in the last 10 steps | closed pads | hand or a link"
          " | no touch | timed out | time-outs' steps in the box | ... with the gripper closed |")
    print("| --- |" + " ---: |" * 10)
    for name, c in runs.items():
        n = sum(k for k, _, _ in closed[name])
        box = sum(k * b for k, b, _ in closed[name]) / max(1, n)
        shut = sum(k * x for k, _, x in closed[name]) / max(1, n)
        print(f"| {name} | {c['episodes']} | {c['success'] / c['episodes']:.3f} | {c['fell']} | {c['open_pads']} | "
              f"{c['closed_pads']} | {c['hand_or_link']} | {c['no_touch']} | {c['timeouts']} | {box:.2f} | {shut:.2f} |")


if __name__ == "__main__":
    gpu_s33.table(SOURCES + tuple(gpu_s33.SOURCES[4:]))
    print()
    per_object(SOURCES)
    print()
    falls()
