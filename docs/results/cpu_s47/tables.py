"""The tables of this folder's README: session 47's CPU w/o ADV robots (OGAR, `open_pads`, R_b on
the parts, every environment on the scripted train patterns; eval/) and its half-scripted mix
(eval_half/) beside session 46's three-way mix, the earlier GraspARL runs and session 41's CPU
vanilla RL, all on session 15's protocol and episodes; then per object and seed. Run from the
repository root: python3 docs/results/cpu_s47/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("cpu_s46_tables", "docs/results/cpu_s46/tables.py")
cpu_s46 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cpu_s46)
gpu_s41 = cpu_s46.gpu_s41

SOURCES = (("docs/results/cpu_s47/eval", "no_adv_parts",
            "w/o ADV: OGAR (`open_pads`, R_b on parts), scripted train patterns only, CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s47/eval_half", "grasparl_fsp_half_scripted",
            "GraspARL, fictitious self-play, half of the environments on the scripted train patterns, "
            "CPU, 2.7 M + 0.3 M"),
           ) + cpu_s46.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
