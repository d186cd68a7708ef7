#!/bin/bash
# Session 36, GPU (prepared; no device started in session 36). Issue 2 first: the contact cap's
# step timing (gpu_s36_bench.sh, BENCH=1). Issue 3 then: session 35's run
# (docs/results/gpu_s34: 2 M env steps per seed, 16 minibatches) again with the contacts capped
# at 16 (TAG=s36 POINTS=6 MB=16 STEPS=2 MC=16 for docs/results/gpu_s33/gpu_s33_train.sh): does
# the cap change what is learnt, and what does it buy in training throughput? Later calls
# (BENCH=0) resume the run on the warm machine.
# usage: LIM=585 bash docs/results/gpu_s36/gpu_s36.sh   (carrying .whl), then BENCH=0 LIM=... again
set -u
T0=$(date +%s); LIM=${LIM:-585}; BENCH=${BENCH:-1}
[ "$BENCH" = 1 ] && bash "$(dirname "$0")/gpu_s36_bench.sh"
TAG=s36 POINTS=6 MB=16 STEPS=2 MC=16 LIM=$(( LIM - ($(date +%s) - T0) )) bash docs/results/gpu_s33/gpu_s33_train.sh
