#!/bin/bash
# Session 48: training throughput (`grasparl bench train`, adversarial mode, 5 iterations) at the
# default batch of 4,096 environments with the default config and with the residual mover
# (./bench_residual.toml), one process each on the same card, one call carrying .whl.
# usage: bash docs/results/gpu_s48/bench_residual.sh
set -u
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
btrain() {  # CONFIG NAME
  timeout 170 $G bench train --config $1 --backend mjx --batch 4096 --iterations 5 --json \
    > $OUT/bench_train_4096_$2.json 2>> $OUT/bench_train.err; echo "train $2 rc=$?"
}
btrain configs/grasparl.toml defaults
btrain docs/results/gpu_s48/bench_residual.toml residual
cat $OUT/bench_train_4096_*.json
