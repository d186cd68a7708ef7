#!/bin/bash
# Session 38, GPU, benchmarks only (about 6 min). Issue 2: the environment step at batch 8192 with
# the contact cap (16, the default) at solver settings between the default 6 / 8 and the 3 / 5 that
# session 37 timed at 146,073 control steps/s and rejected for fidelity (`grasparl bench env
# --solver ITER,LS`): which of Newton iterations and line-search iterations costs the time?
# usage: bash docs/results/gpu_s38/gpu_s38_bench.sh   (carrying .whl)
set -u
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
# most wanted first: a call cut short keeps what ran
for s in 6,8 6,4 4,8 5,5 4,6 6,6; do
  timeout 100 $G bench env --backend mjx --batch 8192 --steps 50 --json --solver $s \
    2>>$OUT/bench.err | tee -a $OUT/bench_env_solvers.jsonl
done
