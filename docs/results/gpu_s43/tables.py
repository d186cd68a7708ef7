"""The tables of this folder's README: session 43's GraspARL robots (population-based finetuning
against one shared pool, opponents drawn by win rate; eval/) beside session 41's robots of the same
config with a pool per seed and uniform draws, session 42's finetuned with SPEC's collision check,
and vanilla RL on the same schedule, on session 15's protocol and episodes; then per object and
seed. Run from the repository root: python3 docs/results/gpu_s43/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s42_tables", "docs/results/gpu_s42/tables.py")
gpu_s42 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s42)
gpu_s41 = gpu_s42.gpu_s41

SOURCES = (("docs/results/gpu_s43/eval", "gpu_grasparl_parts_7030_pop_wr",
            "GraspARL `open_pads`, R_b on parts, population finetuning by win rate, H200 (MJX), 2.1 M + 0.9 M"),) \
    + gpu_s42.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
