"""The tables of this folder's README: session 48's CPU residual run and session 41's vanilla RL
run on training seeds 3-5 (eval/, eval_vanilla/) beside every run of ../cpu_s51/tables.py
(session 15's protocol and episodes), then per object, then six seeds of each (0-2:
../cpu_s48/eval, ../cpu_s41/eval): the mean of the seeds' success rates with its standard error over seeds.
Run from the repository root: python3 docs/results/cpu_s54/tables.py"""

import importlib.util


def _load(name: str, path: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


cpu_s51 = _load("cpu_s51_tables", "docs/results/cpu_s51/tables.py")
gpu_s49 = _load("gpu_s49_tables", "docs/results/gpu_s49/tables.py")  # its six_seeds table
gpu_s41 = cpu_s51.gpu_s41

SOURCES = (("docs/results/cpu_s54/eval_vanilla", "vanilla_rl_lowrate_s345",
            "vanilla RL, CPU, 2.7 M + 0.3 M at 1e-4 (session 41's run), **training seeds 3-5**"),
           ("docs/results/cpu_s54/eval", "grasparl_residual_s345",
            "GraspARL, fictitious self-play, residual mover (session 48's run), **training seeds 3-5**, "
            "CPU, 2.7 M + 0.3 M"),
           ) + cpu_s51.SOURCES
SEEDS = (("GraspARL, residual mover, seeds 0-5", (("docs/results/cpu_s48/eval", "grasparl_residual"),
                                                  ("docs/results/cpu_s54/eval", "grasparl_residual_s345"))),
         ("vanilla RL, seeds 0-5", (("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s41"),
                                    ("docs/results/cpu_s54/eval_vanilla", "vanilla_rl_lowrate_s345"))))


if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
    print()
    gpu_s49.six_seeds(SEEDS, "robots (native physics, CPU)")
