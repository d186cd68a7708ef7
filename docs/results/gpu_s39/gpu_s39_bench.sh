#!/bin/bash
# Session 39 (not run in session 39: its device time was spent): GPU benchmarks in two calls of
# about 8 min each, carrying .whl (this tree's abi3 wheel and the cp312 wheels of mujoco,
# mujoco-mjx, brax, trimesh, glfw, websockets).
# PART=1, issue 2: `grasparl bench env` at batch 8192 with the default (4 / 6, 16 contacts), with
#   4 / 4 (the fit of docs/results/gpu_s38 predicts about 123,000 control steps/s), and with the
#   contact cap at 12 and 8 (CPU fidelity: docs/results/cpu_s39); then training throughput at
#   4096 environments with the default config and with the old 6 / 8 solver, for the ratio.
# PART=2: training throughput at 8192 / 16384 environments, then where the physics step's time
#   goes (`python -m jax_env.profile --parts variants --settle 20`: as it is, without the
#   constraint solver, without contacts, one solver / line-search iteration, one object for every
#   environment).
# usage: PART=1 bash docs/results/gpu_s39/gpu_s39_bench.sh; then PART=2
set -u
PART=${PART:-1}
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
D=docs/results/gpu_s39
if [ "$PART" = 1 ]; then
  for a in "--solver 4,6" "--solver 4,4" "--max-contacts 12" "--max-contacts 8"; do
    timeout 95 $G bench env --backend mjx --batch 8192 --steps 50 --json $a \
      2>>$OUT/bench.err | tee -a $OUT/bench_env.jsonl
  done
  timeout 80 $G bench train --config configs/grasparl.toml --backend mjx --batch 4096 \
    --iterations 5 --json > $OUT/bench_train_4096.json 2> $OUT/bench_train.err; echo "train rc=$?"
  timeout 80 $G bench train --config $D/grasparl_solver_6_8.toml --backend mjx --batch 4096 \
    --iterations 5 --json > $OUT/bench_train_4096_6_8.json 2>> $OUT/bench_train.err; echo "train 6/8 rc=$?"
else
  timeout 200 $G bench train --config configs/grasparl.toml --backend mjx --batch 8192,16384 \
    --iterations 5 --json > $OUT/bench_train_8192_16384.json 2> $OUT/bench_train.err; echo "train rc=$?"
  # the installed package, not the checkout's (which lacks the compiled extension)
  (cd /tmp && timeout 250 python3 -m jax_env.profile --batch 8192 --parts variants --settle 20 \
    > $OUT/profile_variants_8192.json 2> $OUT/profile.err); echo "profile rc=$?"
  grep physics $OUT/profile.err
fi
grep -h "env_steps_per_s\|control_steps_per_s" $OUT/*.json* 2>/dev/null
