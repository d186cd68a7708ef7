"""The tables of this folder's README: session 42's GraspARL robots (finetuned with SPEC's
collision check; eval/) beside session 41's robots of the same config without it and vanilla RL
on the same schedule (docs/results/gpu_s41/eval), on session 15's protocol and episodes; then per
object and seed with the misses at speed <= 0.5, then what touched the object before each fall
(misses.jsonl, from gpu_s41/misses.py). Run from the repository root:
python3 docs/results/gpu_s42/tables.py"""

import importlib.util

_spec = importlib.util.spec_from_file_location("gpu_s41_tables", "docs/results/gpu_s41/tables.py")
gpu_s41 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gpu_s41)

SOURCES = (("docs/results/gpu_s42/eval", "gpu_grasparl_parts_7030_ft_any",
            "GraspARL `open_pads`, R_b on parts, finetuned with SPEC's collision check, H100 (MJX), 2.1 M + 0.9 M"),) \
    + gpu_s41.SOURCES[1:3]

if __name__ == "__main__":
    gpu_s41.gpu_s33.table(SOURCES)
    print()
    gpu_s41.per_object(SOURCES)
    print()
    gpu_s41.falls("docs/results/gpu_s42/misses.jsonl")
    print()
    gpu_s41.falls()  # session 41's rows, the same episodes
