"""The tables of this folder's README: training seeds 3-5 of session 48's residual-mover GraspARL
run and of vanilla RL, trained in session 50 on one H100 (eval/), beside the earlier GPU runs on
session 15's protocol and episodes; per object and seed; then the six-seed comparison that pools
these seeds with session 49's seeds 0-2 (H200, ../gpu_s48/eval), with the standard error of the
mean over seeds. Run from the repository root: python3 docs/results/gpu_s49/tables.py"""

import collections
import csv
import gzip
import importlib.util
import statistics

_spec = importlib.util.spec_from_file_location("gpu_s48_tables", "docs/results/gpu_s48/tables.py")
gpu_s48 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s48)
gpu_s41 = gpu_s48.gpu_s41

SOURCES = (("docs/results/gpu_s49/eval", "gpu_grasparl_residual_s345",
            "GraspARL, **residual mover** (session 48's run), training seeds 3-5, H100 (MJX), 2.1 M + 0.9 M"),
           ("docs/results/gpu_s49/eval", "gpu_vanilla_rl_7030_s345",
            "vanilla RL, 70 / 30 schedule, training seeds 3-5, beside it on the same H100 (MJX), 2.1 M + 0.9 M"),
           ) + gpu_s48.SOURCES

# (label, [(eval folder, method)]): each eval's seeds 0-2 are its run's training seeds
SIX_SEEDS = (("GraspARL, residual mover", (("docs/results/gpu_s48/eval", "gpu_grasparl_residual"),
                                           ("docs/results/gpu_s49/eval", "gpu_grasparl_residual_s345"))),
             ("vanilla RL, 70 / 30", (("docs/results/gpu_s48/eval", "gpu_vanilla_rl_7030_s49"),
                                      ("docs/results/gpu_s49/eval", "gpu_vanilla_rl_7030_s345"))))


def per_seed(parts: tuple) -> dict[bool, list[float]]:
    """One success rate per training seed, at speed <= 0.5 (key True) and above it (False)."""
    rates = {True: [], False: []}
    for folder, method in parts:
        wins = collections.defaultdict(list)  # (low, seed) -> successes
        for r in csv.DictReader(gzip.open(f"{folder}/results.csv.gz", "rt")):
            if r["method"] == method:
                wins[float(r["speed_hi"]) <= 0.5 + 1e-9, int(r["seed"])].append(r["success"] == "true")
        for (low, _), v in sorted(wins.items(), key=lambda kv: kv[0][1]):
            rates[low].append(sum(v) / len(v))
    return rates


def six_seeds(sources: tuple = SIX_SEEDS, robots: str = "robots (6 seeds: 0-2 H200, 3-5 H100)") -> None:
    """The mean of the seeds' success rates ± its standard error, then each seed (../cpu_s54 reuses it)."""
    print(f"| {robots} | SR <= 0.5 (± s.e. over seeds) | per seed | SR > 0.5 (± s.e.) | per seed |")
    print("| --- | ---: | --- | ---: | --- |")
    for label, parts in sources:
        cells, rates = [], per_seed(parts)
        for low in (True, False):
            r = rates[low]
            se = statistics.stdev(r) / len(r) ** 0.5
            cells += [f"{statistics.mean(r):.3f} ± {se:.3f}", " / ".join(f"{x:.3f}" for x in r)]
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
    print()
    six_seeds()
