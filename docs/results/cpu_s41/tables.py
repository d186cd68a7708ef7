"""The table of this folder's README: session 22's vanilla RL run trained again at today's physics
(eval/), session 22's robots scored again at today's physics (eval/) and as session 22 scored them
(6 / 8; ../cpu_s22/eval), beside session 41's GPU-trained vanilla RL. Run from the repository
root: python3 docs/results/cpu_s41/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s33_tables", "docs/results/gpu_s33/tables.py")
gpu_s33 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s33)

SOURCES = (("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s41", "vanilla RL, CPU, trained at today's physics (4 / 4), scored at today's"),
           ("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s22", "vanilla RL, CPU, session 22's robots (trained at 6 / 8), scored at today's physics"),
           ("docs/results/cpu_s22/eval", "vanilla_rl_lowrate", "vanilla RL, CPU, session 22's robots, scored at 6 / 8 (session 22)"),
           ("docs/results/gpu_s41/eval", "gpu_vanilla_rl_9010", "vanilla RL, H100 (MJX, 4 / 4, 6 contacts), the same schedule (session 41)"))

if __name__ == "__main__":
    gpu_s33.table(SOURCES)
