"""The tables of this folder's README: session 47's GraspARL robots (session 46's three-way mix on
the GPU: a third of the environments on the scripted train patterns, a third against frozen pool
movers, the rest against the learning mover; eval/) beside session 45's fictitious self-play,
sessions 41-43's GraspARL runs and vanilla RL on the same schedule, on session 15's protocol and
episodes; then per object and seed.
Run from the repository root: python3 docs/results/gpu_s47/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s45_tables", "docs/results/gpu_s45/tables.py")
gpu_s45 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s45)
gpu_s41 = gpu_s45.gpu_s41

SOURCES = (("docs/results/gpu_s47/eval", "gpu_grasparl_fsp_mixed",
            "GraspARL `open_pads`, R_b on parts, three-way mix (scripted_share 0.34, pool_share "
            "0.33), population finetuning by win rate, H200 (MJX), 2.1 M + 0.9 M"),) + gpu_s45.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
