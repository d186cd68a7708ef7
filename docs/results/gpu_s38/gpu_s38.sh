#!/bin/bash
# Session 38, GPU (issue 3): GraspARL `open_pads` and vanilla RL, three seeds x 256 environments
# each (the CPU runs' batch per seed: session 37 found on the CPU, docs/results/cpu_s37, that
# 1,024 per seed learns less per env step: 0.757 against 0.920 for vanilla RL at 2 M), 3 M env
# steps per seed (2.7 M at 3e-4, selection, 0.3 M finetuning at 1e-4), the configs' 4 PPO
# minibatches, the default physics (6 / 8 solver, contacts capped at 16). The GPU's part is the
# wall time of many small iterations side by side. Later calls resume on the warm machine (STEPS
# and BATCH must stay the same). Build the wheel from the tree that runs and carry .whl.
# usage: LIM=585 bash docs/results/gpu_s38/gpu_s38.sh, then LIM=... again
set -u
TAG=s38 POINTS=5 BATCH=256 STEPS=${STEPS:-3} LIM=${LIM:-585} bash docs/results/gpu_s33/gpu_s33_train.sh
