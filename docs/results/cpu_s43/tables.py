"""The tables of this folder's README: session 43's four CPU GraspARL robot sets (one training
phase, selection and shared pool; four finetunings against that pool: uniform draws, win-rate
draws, win-rate draws to the power 4 (eval_p4/), actions repeated up to 10 steps; eval/) beside
session 42's finetuning of the same training phase with a pool per seed (../cpu_s42/eval) and
session 41's CPU vanilla RL (../cpu_s41/eval), all on session 15's protocol and episodes; then per
object and seed. Run from the repository root: python3 docs/results/cpu_s43/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s42_tables", "docs/results/cpu_s42/tables.py")
cpu_s42 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s42)
gpu_s41 = cpu_s42.gpu_s41

SOURCES = (("docs/results/cpu_s43/eval", "grasparl_parts_pop",
            "GraspARL `open_pads`, R_b on parts, population finetuning (one shared pool), uniform draws, CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s43/eval", "grasparl_parts_pop_wr",
            "the same, opponents drawn by win rate (a branch), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s43/eval_p4", "grasparl_parts_pop_wr4",
            "the same, opponents drawn by win rate, weights to the power 4 (a branch), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s43/eval", "grasparl_parts_pop_rep10",
            "the same, uniform draws, mover actions repeated 1-10 steps (a branch), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s42/eval", "grasparl_parts_ft_pads",
            "GraspARL `open_pads`, R_b on parts, a pool per seed, uniform draws (session 42), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s41", "vanilla RL, CPU, 2.7 M + 0.3 M at 1e-4 (session 41)"))

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
