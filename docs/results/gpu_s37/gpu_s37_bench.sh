#!/bin/bash
# Session 37, GPU, benchmarks only (about 9 min). Issue 2: the environment step with MJX's
# contacts capped (`grasparl bench env --max-contacts N`; 0 = every slot, 79 contacts and 222
# constraint rows; 16 = 32 contacts, 91 rows) at batch 8192, then the cap at batch 2048 and 16384
# (is the step bound by kernel latency or by work?) and with the 3 / 5 solver. Issue 3: training
# throughput (`grasparl bench train`, configs/grasparl.toml at its default batch 4096) with every
# slot and with the cap.
# usage: bash docs/results/gpu_s37/gpu_s37_bench.sh   (carrying .whl)
set -u
source docs/results/device_setup.sh  # the carried wheels, PYTHONPATH, the JAX cache, G, $OUT/device.txt
mkdir -p runs/cfg
bench() {  # batch max_contacts [extra args]; results land one line at a time
  timeout 100 $G bench env --backend mjx --batch $1 --steps 50 --json --max-contacts $2 "${@:3}" \
    2>>$OUT/bench.err | tee -a $OUT/bench_env_contacts.jsonl
}
# most wanted first: a call cut short keeps what ran
bench 8192 0; bench 8192 16
for mc in 0 16; do
  printf 'extends = "%s/configs/grasparl.toml"\n[env]\nmax_contacts = %s\n' $PWD $mc > runs/cfg/train_mc$mc.toml
  timeout 150 $G bench train --config runs/cfg/train_mc$mc.toml --backend mjx --iterations 5 --json \
    2>>$OUT/bench.err | tee $OUT/bench_train_4096_mc$mc.json
done
bench 2048 16; bench 16384 16; bench 8192 16 --solver 3,5
