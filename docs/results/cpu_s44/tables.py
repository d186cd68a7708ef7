"""The tables of this folder's README: session 44's two CPU branches of session 43's power-4
finetuning (draw seeds 1 and 2; eval/) beside session 43's own (draw seed 0), its other finetunings
of the same training phase and session 41's CPU vanilla RL, all on session 15's protocol and
episodes; then per object and seed. Run from the repository root:
python3 docs/results/cpu_s44/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s43_tables", "docs/results/cpu_s43/tables.py")
cpu_s43 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s43)
gpu_s41 = cpu_s43.gpu_s41

SOURCES = (("docs/results/cpu_s44/eval", "grasparl_parts_pop_wr4_d1",
            "GraspARL, shared pool, win-rate draws to the power 4, draw seed 1 (a branch), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s44/eval", "grasparl_parts_pop_wr4_d2",
            "the same, draw seed 2 (a branch), CPU, 2.7 M + 0.3 M")) + cpu_s43.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
