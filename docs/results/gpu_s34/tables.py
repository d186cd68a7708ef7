"""The table of this folder's README: the GPU-trained robots of the run session 34 prepared and
session 35 ran (16 PPO minibatches, 2 M env steps, selected and finetuned; eval/) beside
session 33's GPU robots (4 minibatches, 2.10 M, before selection) and the CPU-trained robots, all
on session 15's protocol and episodes (5 episodes per slot, three seeds, run seed 0, native
physics). Run from the repository root:
python3 docs/results/gpu_s34/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s33_tables", "docs/results/gpu_s33/tables.py")
gpu_s33 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s33)

SOURCES = (("docs/results/gpu_s34/eval", "gpu_vanilla_rl", "vanilla RL, H200 (MJX), 16 minibatches, 2.03 M, selected and finetuned"),
           ("docs/results/gpu_s34/eval", "gpu_grasparl_open_pads", "GraspARL `open_pads`, H200 (MJX), 16 minibatches, 2.03 M, selected and finetuned"),
           *gpu_s33.SOURCES)

if __name__ == "__main__":
    gpu_s33.table(SOURCES)
