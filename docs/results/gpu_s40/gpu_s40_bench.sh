#!/bin/bash
# Session 40: issue 2's environment step on the GPU, one call of under 10 min, carrying .whl
# (this tree's abi3 wheel and the cp312 wheels of mujoco, mujoco-mjx, brax, trimesh, glfw,
# websockets). Replaces session 39's unrun gpu_s39_bench.sh PART=1 for the environment.
# PART=env: `grasparl bench env` at batch 8192 for the default (4 / 6, 16 contacts, the baseline
#   of this call), 4 / 4, the contact cap at 8, both together, then where the physics step's time
#   goes (`python -m jax_env.profile --parts variants --settle 20`), then the cap at 12.
# PART=train: two more settings of the step (4 / 4 with the cap at 6; 4 / 3 with the cap at 8),
#   then training throughput (`grasparl bench train`) at 4096 environments with the default
#   config and with 4 / 4 and the cap at 8 (`grasparl_4_4_cap8.toml`), and at 8192 with the latter.
# PART=defaults: after the defaults became 4 / 4 with the cap at 6 (this session's commit), the
#   issue's command (`bench env --batch 1024,4096,8192`) and training throughput at 4096 and 8192
#   environments, all at the defaults.
# usage: PART=env bash docs/results/gpu_s40/gpu_s40_bench.sh; then PART=train; then PART=defaults
set -u
PART=${PART:-env}
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
benv() {  # one setting per process: MJX reads the solver and the cap when it compiles
  timeout 90 $G bench env --backend mjx --batch 8192 --steps 50 --json "$@" \
    2>>$OUT/bench.err | tee -a $OUT/bench_env.jsonl
}
btrain() {  # BATCH CONFIG NAME
  timeout 150 $G bench train --config $2 --backend mjx --batch $1 --iterations 5 --json \
    > $OUT/bench_train_$3.json 2>> $OUT/bench_train.err; echo "train $3 rc=$?"
}
if [ "$PART" = defaults ]; then
  timeout 240 $G bench env --backend mjx --batch 1024,4096,8192 --steps 50 --json \
    2>>$OUT/bench.err | tee $OUT/bench_env_defaults.json
  btrain 4096 configs/grasparl.toml 4096_defaults
  btrain 8192 configs/grasparl.toml 8192_defaults
elif [ "$PART" = env ]; then
  benv
  benv --solver 4,4
  benv --max-contacts 8
  benv --solver 4,4 --max-contacts 8
  # the installed package, not the checkout's (which lacks the compiled extension)
  (cd /tmp && timeout 200 python3 -m jax_env.profile --batch 8192 --parts variants --settle 20 \
    > $OUT/profile_variants_8192.json 2> $OUT/profile.err); echo "profile rc=$?"
  grep physics $OUT/profile.err
  benv --max-contacts 12
else
  benv --solver 4,4 --max-contacts 6
  benv --solver 4,3 --max-contacts 8
  btrain 4096 configs/grasparl.toml 4096_4_6_cap16  # the defaults when it ran (4 / 6, 16)
  btrain 4096 docs/results/gpu_s40/grasparl_4_4_cap8.toml 4096_4_4_cap8
  btrain 8192 docs/results/gpu_s40/grasparl_4_4_cap8.toml 8192_4_4_cap8
fi
grep -h "env_steps_per_s\|control_steps_per_s" $OUT/*.json* 2>/dev/null
