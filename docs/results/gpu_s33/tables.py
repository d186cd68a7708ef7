"""The table of this folder's README: SR at speed ratios <= 0.5, above and over all speeds, per
test pattern at <= 0.5, and fall-offs, for the GPU-trained robots (eval/) beside the CPU-trained
robots of the same protocol and episodes (session 15's: 5 episodes per slot, three seeds, run
seed 0; docs/results/cpu_s22/eval, cpu_s21/eval_selected). Run from the repository root:
python3 docs/results/gpu_s33/tables.py (docs/results/gpu_s34/tables.py reuses `table`)"""

import csv
import gzip

PATTERNS = ("arc", "oval", "random_waypoint", "random_action")
SOURCES = (("docs/results/gpu_s33/eval", "gpu_vanilla_rl", "vanilla RL, H200 (MJX), 2.10 M, before selection"),
           ("docs/results/gpu_s33/eval", "gpu_grasparl_open_pads", "GraspARL `open_pads`, H200 (MJX), 2.10 M, before selection"),
           ("docs/results/cpu_s22/eval", "vanilla_rl_lowrate_selected", "vanilla RL, CPU (native), the selected candidate (<= 2.7 M), before finetuning"),
           ("docs/results/cpu_s21/eval_selected", "grasparl_open_pads_selected", "GraspARL `open_pads`, CPU (native), the selected candidate (<= 2.7 M), before finetuning"),
           ("docs/results/cpu_s22/eval", "vanilla_rl_lowrate", "vanilla RL, CPU (native), 3 M, selected and finetuned"),
           ("docs/results/cpu_s21/eval_selected", "grasparl_open_pads", "GraspARL `open_pads`, CPU (native), 3 M, selected and finetuned"))


def rate(sel: list, key: str = "success") -> str:
    return f"{sum(r[key] == 'true' for r in sel) / len(sel):.3f}" if sel else "-"


def table(sources: tuple) -> None:
    """Print one markdown row per (eval folder, method, label) of `sources`."""
    print("| robot | SR, speed <= 0.5 | SR > 0.5 | all speeds | " + " | ".join(f"{p}, <= 0.5" for p in PATTERNS)
          + " | fell off at <= 0.5 |")
    print("| --- |" + " ---: |" * (4 + len(PATTERNS)))
    for folder, method, label in sources:
        e = [r for r in csv.DictReader(gzip.open(f"{folder}/results.csv.gz", "rt")) if r["method"] == method]
        lo = [r for r in e if float(r["speed_hi"]) <= 0.5 + 1e-9]
        hi = [r for r in e if float(r["speed_hi"]) > 0.5 + 1e-9]
        print(f"| {label} | {rate(lo)} | {rate(hi)} | {rate(e)} | "
              + " | ".join(rate([r for r in lo if r["pattern"] == p]) for p in PATTERNS) + f" | {rate(lo, 'fell')} |")


if __name__ == "__main__":
    table(SOURCES)
