"""The tables of this folder's README: session 50's CPU robots of the GPU's residual-mover config
on native physics (eval/) beside session 48's CPU residual run (2.7 M + 0.3 M, a pool of 64 drawn
uniformly), the earlier CPU runs and session 41's CPU vanilla RL, all on session 15's protocol
and episodes; then per object and seed.
Run from the repository root: python3 docs/results/cpu_s50/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s49_tables", "docs/results/cpu_s49/tables.py")
cpu_s49 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s49)
gpu_s41 = cpu_s49.gpu_s41

SOURCES = (("docs/results/cpu_s50/eval", "grasparl_residual_gpu_schedule",
            "GraspARL, fictitious self-play, residual mover, **the GPU's config** (2.1 M + 0.9 M, "
            "pool of 48 drawn by win rate), CPU, native physics"),
           ) + cpu_s49.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
