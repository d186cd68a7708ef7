#!/bin/bash
# Session 41, GPU (issue 3): the three configs of this folder trained side by side on one card,
# one process each (three seeds x 256 environments per process, MJX, today's default physics):
# vanilla RL on GraspARL's 90 / 10 schedule, vanilla RL on a 70 / 30 schedule, and GraspARL
# `open_pads` with R_b on the object's parts on the 70 / 30 schedule. Each call continues the last
# with --resume on the warm machine (a checkpoint with its pools is too large to bring back).
# What comes back: one archive per run (config, metrics, summary, log, the robots' and movers'
# policy files; no checkpoints, pools or candidates), walls.txt and the card's utilisation.
# usage (carrying .whl with this tree's wheel): LIM=585 bash docs/results/gpu_s41/gpu_s41.sh,
#        then again with the LIM that the device time left allows. Another session's runs: set
#        D (the folder of their configs), RUNS (config names without .toml) and TAG (runs/TAG).
set -u
T0=$(date +%s); LIM=${LIM:-585}; TAG=${TAG:-s41}; R=runs/$TAG; D=${D:-docs/results/gpu_s41}
RUNS=${RUNS:-"vanilla_rl_9010 vanilla_rl_7030 grasparl_parts_7030"}
MF=$(python3 -c "print(round(0.9 / len('$RUNS'.split()), 2))")  # the card's memory shared (0.3 each for three)
left() { echo $(( LIM - ($(date +%s) - T0) )); }
source docs/results/device_setup.sh
mkdir -p $R
cat $OUT/device.txt >> $R/device.txt
nvidia-smi --query-gpu=timestamp,utilization.gpu,memory.used --format=csv,noheader -l 20 >> $R/gpu_util.csv &
SMI=$!
pack() {
  for n in $RUNS; do
    tar czf $OUT/${TAG}_$n.tgz --exclude='checkpoints' --exclude='pool' --exclude='candidates' $R/$n $R/$n.log 2>/dev/null
  done
  cp $R/walls.txt $R/gpu_util.csv $R/device.txt $OUT/ 2>/dev/null
  ls -la $OUT
}
trap 'kill $SMI 2>/dev/null; pack' EXIT
train() {  # name
  local name=$1 res=""
  grep -qs '"finished": *true' $R/$name/summary.json && { echo "$name done"; return 0; }
  [ -f $R/$name/state.json ] && res="--resume" || res="--config $D/$name.toml"
  # --max-minutes counts from after the backend's start-up, and the iteration, monitor or
  # selection candidate under way at the deadline ends before the checkpoint: 120 s of margin
  # before the timeout (60 until session 44, when two of session 43's three calls hit it, rc 124)
  local m=$(python3 -c "print(max(0.5, ($(left) - 120) / 60))")
  local s=$(date +%s)
  XLA_PYTHON_CLIENT_MEM_FRACTION=$MF timeout $(( $(left) - 15 )) $G train $res --out $R/$name \
    --max-minutes $m --quiet >> $R/$name.log 2>&1
  echo "$name rc=$? wall=$(( $(date +%s) - s ))s max_minutes=$m" | tee -a $R/walls.txt
}
if [ $(left) -gt 120 ]; then
  P=""; for n in $RUNS; do train $n & P="$P $!"; done
  wait $P
fi
for n in $RUNS; do
  tail -n 1 $R/$n/metrics.jsonl 2>/dev/null | cut -c1-400; echo; tail -n 2 $R/$n.log
done
