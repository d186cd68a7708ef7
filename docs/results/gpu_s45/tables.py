"""The tables of this folder's README: session 45's GraspARL robots (fictitious self-play in the
training phase, `run.pool_share = 0.5`, then session 43's population-based finetuning by win rate;
eval/) beside session 43's robots of the same config without it, sessions 41-42's GraspARL runs and
vanilla RL on the same schedule, on session 15's protocol and episodes; then per object and seed.
Run from the repository root: python3 docs/results/gpu_s45/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s43_tables", "docs/results/gpu_s43/tables.py")
gpu_s43 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s43)
gpu_s41 = gpu_s43.gpu_s41

SOURCES = (("docs/results/gpu_s45/eval", "gpu_grasparl_parts_7030_pop_fsp",
            "GraspARL `open_pads`, R_b on parts, fictitious self-play (pool_share 0.5), population "
            "finetuning by win rate, H200 (MJX), 2.1 M + 0.9 M"),) + gpu_s43.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
