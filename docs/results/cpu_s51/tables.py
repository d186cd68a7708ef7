"""The tables of this folder's README: session 51's CPU residual run with the mover's share of
the plate's action doubled (mover_residual 1.0, eval/) beside session 50's and every earlier run
of ../cpu_s50/tables.py, all on session 15's protocol and episodes; then per object and seed.
Run from the repository root: python3 docs/results/cpu_s51/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s50_tables", "docs/results/cpu_s50/tables.py")
cpu_s50 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s50)
gpu_s41 = cpu_s50.gpu_s41

SOURCES = (("docs/results/cpu_s51/eval", "grasparl_residual_r10",
            "GraspARL, fictitious self-play, residual mover, **mover_residual 1.0** (session 48's "
            "run otherwise), CPU, 2.7 M + 0.3 M"),
           ) + cpu_s50.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
