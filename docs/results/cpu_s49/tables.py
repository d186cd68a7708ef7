"""The tables of this folder's README: session 49's CPU robots of fictitious self-play with the
steering residual mover (env.mover_base = "steer"; eval/) beside session 48's residual mover and
its control, the earlier GraspARL runs and session 41's CPU vanilla RL, all on session 15's
protocol and episodes; then per object and seed.
Run from the repository root: python3 docs/results/cpu_s49/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s48_tables", "docs/results/cpu_s48/tables.py")
cpu_s48 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s48)
gpu_s41 = cpu_s48.gpu_s41

SOURCES = (("docs/results/cpu_s49/eval", "grasparl_steer",
            "GraspARL, fictitious self-play, steering residual mover (turns the scripted train "
            "patterns at their speed), CPU, 2.7 M + 0.3 M"),
           ) + cpu_s48.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
