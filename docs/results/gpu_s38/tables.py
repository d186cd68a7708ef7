"""The table of this folder's README: session 38's GPU-trained robots (3 seeds x 256 environments
per seed, 3 M env steps, selected and finetuned; eval/) beside session 35's GPU robots (1,024 per
seed, 2 M) and the CPU-trained robots of the same protocol and episodes (session 15's: 5
episodes per slot, three seeds, run seed 0, native physics). Run from the repository root:
python3 docs/results/gpu_s38/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s33_tables", "docs/results/gpu_s33/tables.py")
gpu_s33 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s33)

SOURCES = (("docs/results/gpu_s38/eval", "gpu_vanilla_rl", "vanilla RL, H200 (MJX), 3 x 256 envs, 3.01 M, selected and finetuned"),
           ("docs/results/gpu_s38/eval", "gpu_grasparl_open_pads", "GraspARL `open_pads`, H200 (MJX), 3 x 256 envs, 3.01 M, selected and finetuned"),
           ("docs/results/gpu_s34/eval", "gpu_vanilla_rl", "vanilla RL, H200 (MJX), 3 x 1024 envs, 2.03 M, selected and finetuned (session 35)"),
           ("docs/results/gpu_s34/eval", "gpu_grasparl_open_pads", "GraspARL `open_pads`, H200 (MJX), 3 x 1024 envs, 2.03 M, selected and finetuned (session 35)"),
           *gpu_s33.SOURCES[4:])

if __name__ == "__main__":
    gpu_s33.table(SOURCES)
