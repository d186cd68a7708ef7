#!/bin/bash
# Session 50: what MJX's contact cap of 16 (./grasparl_residual_c16.toml) costs the residual run
# against today's 6 (../gpu_s48/grasparl_residual.toml) in training throughput, at the runs' own
# shape (three seeds x 256 environments, adversarial mode with fictitious self-play, 5 timed
# iterations after a compiling one), one process after the other on one card, one call carrying .whl.
# usage: bash docs/results/gpu_s50/bench_c16.sh
set -u
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
btrain() {  # CONFIG NAME
  timeout 250 $G bench train --config $1 --backend mjx --seeds 3 --batch 256 --iterations 5 --json \
    > $OUT/bench_train_3x256_$2.json 2>> $OUT/bench_train.err; echo "train $2 rc=$?"
}
# cap 16 first: session 50's device time ran out before its half; session 51 reran both in one call
btrain docs/results/gpu_s50/grasparl_residual_c16.toml residual_c16
btrain docs/results/gpu_s48/grasparl_residual.toml residual_c6
cat $OUT/bench_train_3x256_*.json
du -sm runs/jaxcache | tee $OUT/jaxcache_mb.txt  # what carrying the compilation cache would cost
