#!/bin/bash
# Session 34, GPU (issue 3): session 33's run with the CPU runs' gradient steps per env step. At
# 1,024 environments per seed, 16 PPO minibatches per epoch for both agents make a minibatch 64
# environments x 32 steps, the CPU's 256 / 4; and 6 learning-curve points instead of 10 (on the
# GPU the monitor costs as much as 8 iterations). Everything else as
# docs/results/gpu_s33/gpu_s33_train.sh (GraspARL `open_pads` and vanilla RL, three seeds each,
# side by side; 90 % training at 3e-4, selection, 10 % finetuning at 1e-4).
# usage: STEPS=2 LIM=585 bash docs/results/gpu_s34/gpu_s34_train.sh   (carrying .whl), then again
#        with the LIM that the device time leaves
TAG=s34 POINTS=6 MB=16 exec bash "$(dirname "$0")/../gpu_s33/gpu_s33_train.sh"
