"""The tables of this folder's README: session 42's two CPU GraspARL robot sets (one training
phase, two finetunings: SPEC's collision check and `open_pads`; eval/) beside session 41's CPU
vanilla RL at today's physics (../cpu_s41/eval) and session 14's `open_pads` robots as session 21
scored them (6 / 8 physics), all on session 15's protocol and episodes; then per object and seed
with the misses at speed <= 0.5. Run from the repository root: python3 docs/results/cpu_s42/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s41_tables", "docs/results/gpu_s41/tables.py")
gpu_s41 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s41)

SOURCES = (("docs/results/cpu_s42/eval", "grasparl_parts_ft_any",
            "GraspARL `open_pads`, R_b on parts, finetuned with SPEC's collision check, CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s42/eval", "grasparl_parts_ft_pads",
            "GraspARL `open_pads`, R_b on parts, finetuned with `open_pads` (the same selected robots), CPU, 2.7 M + 0.3 M"),
           ("docs/results/cpu_s41/eval", "vanilla_rl_lowrate_s41", "vanilla RL, CPU, 2.7 M + 0.3 M at 1e-4 (session 41)"),
           ("docs/results/cpu_s21/eval_selected", "grasparl_open_pads",
            "GraspARL `open_pads`, CPU, 2.7 M + 0.3 M (session 14's robots, scored at 6 / 8 in session 21)"))

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
