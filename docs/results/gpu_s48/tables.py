"""The tables of this folder's README: session 48's GraspARL robots with the residual mover (run
in session 49 on an H200; eval/) beside vanilla RL trained side by side on the same card, and the
earlier GPU runs (sessions 41-47) on session 15's protocol and episodes; then per object and seed.
Run from the repository root: python3 docs/results/gpu_s48/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s47_tables", "docs/results/gpu_s47/tables.py")
gpu_s47 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s47)
gpu_s41 = gpu_s47.gpu_s41

SOURCES = (("docs/results/gpu_s48/eval", "gpu_grasparl_residual",
            "GraspARL `open_pads`, R_b on parts, fictitious self-play, **residual mover** "
            "(mover_base scripted, mover_residual 0.5), H200 (MJX), 2.1 M + 0.9 M"),
           ("docs/results/gpu_s48/eval", "gpu_vanilla_rl_7030_s49",
            "vanilla RL, 70 / 30 schedule, trained beside it on the same H200 (MJX), 2.1 M + 0.9 M"),
           ) + gpu_s47.SOURCES

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
