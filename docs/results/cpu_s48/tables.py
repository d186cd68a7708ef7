"""The tables of this folder's README: session 48's CPU robots of fictitious self-play with the
residual mover (env.mover_base = "scripted"; eval/) and of its control, whose mover never learns
(eval_frozen/), beside session 47's w/o ADV and half-scripted runs, the earlier GraspARL runs and
session 41's CPU vanilla RL, all on session 15's protocol and episodes; then per object and seed.
Run from the repository root: python3 docs/results/cpu_s48/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s47_tables", "docs/results/cpu_s47/tables.py")
cpu_s47 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s47)
gpu_s41 = cpu_s47.gpu_s41

SOURCES = (("docs/results/cpu_s48/eval", "grasparl_residual",
            "GraspARL, fictitious self-play, residual mover (bends the scripted train patterns), "
            "CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s48/eval_frozen", "grasparl_residual_frozen",
            "the same, the mover never learning (rate 1e-12), CPU, 2.7 M + 0.3 M"),
           ) + cpu_s47.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
