"""The tables of this folder's README: session 46's two CPU GraspARL robot sets (session 45's
fictitious self-play run with a third of the environments on the scripted train patterns,
eval_mixed/; and with a mover at mover_gamma 0.99, charged r_success for every grasp and every
fall, eval_plans/) beside session 45's run without the mover change, the earlier finetunings and session 41's
CPU vanilla RL, all on session 15's protocol and episodes; then per object and seed. Run from the
repository root: python3 docs/results/cpu_s46/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s45_tables", "docs/results/cpu_s45/tables.py")
cpu_s45 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s45)
gpu_s41 = cpu_s45.gpu_s41

SOURCES = (("docs/results/cpu_s46/eval_mixed", "grasparl_fsp_mixed",
            "GraspARL, fictitious self-play, a third of the environments on the scripted train patterns, "
            "CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s46/eval_plans", "grasparl_fsp_mover_plans",
            "GraspARL, fictitious self-play, mover at gamma 0.99 charged for grasps and falls, "
            "CPU, 2.7 M + 0.3 M"),) + cpu_s45.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
