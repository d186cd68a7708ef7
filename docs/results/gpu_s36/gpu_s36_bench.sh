#!/bin/bash
# Session 36, GPU (prepared; no device started in session 36), benchmarks only (about 5 min).
# Issue 2: the environment step at batch 8192 with MJX's contacts capped
# (`grasparl bench env --max-contacts N`: at most N contacts per friction dimension enter the
# solver, the nearest first; 0 = every slot, 79 contacts and 222 constraint rows), settings
# alternating on one card.
# usage: bash docs/results/gpu_s36/gpu_s36_bench.sh   (carrying .whl)
set -u
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
for mc in 0 16 0 16 24; do  # results land one line at a time: a call cut short keeps what ran
  timeout 100 $G bench env --backend mjx --batch 8192 --steps 50 --json --max-contacts $mc \
    2>>$OUT/bench.err | tee -a $OUT/bench_env_8192_contacts.jsonl
done
