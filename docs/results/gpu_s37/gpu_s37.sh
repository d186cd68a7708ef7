#!/bin/bash
# Session 37, GPU (prepared; not run: the session's device time went to failed starts and to
# gpu_s37_bench.sh). Issue 3: GraspARL `open_pads` and vanilla RL, three seeds x 1,024
# environments each, 5 M env steps per seed (4.5 M at 3e-4, selection, 0.5 M finetuning at 1e-4),
# 16 PPO minibatches, the default physics (6 / 8 solver, contacts capped at 16 since session 37):
# TAG=s37 POINTS=5 MB=16 STEPS=5 for docs/results/gpu_s33/gpu_s33_train.sh. Session 37 found on
# the CPU (docs/results/cpu_s37) that batch 1,024 per seed, not MJX, is what made sessions 33 and
# 35 learn less per env step than the CPU runs, so this run buys env steps instead. Later calls
# resume the run on the warm machine (STEPS must stay the same). Build the wheel from the tree
# that runs (`maturin build --release`) and carry .whl.
# usage: LIM=585 bash docs/results/gpu_s37/gpu_s37.sh, then LIM=... again
set -u
TAG=s37 POINTS=5 MB=16 STEPS=${STEPS:-5} LIM=${LIM:-585} bash docs/results/gpu_s33/gpu_s33_train.sh
