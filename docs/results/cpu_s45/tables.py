"""The tables of this folder's README: session 45's CPU GraspARL robots (fictitious self-play in the
training phase, `run.pool_share = 0.5`, then session 43's uniform shared-pool finetuning; eval/)
beside session 44's and 43's finetunings of the training phase without it and session 41's CPU
vanilla RL, all on session 15's protocol and episodes; then per object and seed. Run from the
repository root: python3 docs/results/cpu_s45/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s44_tables", "docs/results/cpu_s44/tables.py")
cpu_s44 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s44)
gpu_s41 = cpu_s44.gpu_s41

SOURCES = (("docs/results/cpu_s45/eval", "grasparl_parts_pop_fsp",
            "GraspARL, fictitious self-play in training (pool_share 0.5), shared pool, uniform draws, "
            "CPU, 2.7 M + 0.3 M"),) + cpu_s44.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
