#!/bin/bash
# Session 52, CPU (2 cores): does MJX at today's contact cap (6) grasp each object as native
# MuJoCo does? The same robots (../gpu_s48's vanilla RL 70 / 30, trained on MJX at cap 6, three
# seeds) meet the same episodes (four test patterns, speed <= 0.5 in five intervals, six objects,
# 5 episodes per slot, run seed 0) on three physics: native MuJoCo, MJX at cap 6, MJX at cap 16.
# Only the physics differs between the three folders (the episodes' draws depend on the grid, so
# these pair with each other and not with the full-grid evaluations of ../gpu_s48/eval).
# usage: [TAG=NAME] bash docs/results/cpu_s52/fidelity.sh [OBJECTS [METHOD=FOLDER ...]]; default: all
#        objects, vanilla RL; the evaluations go to runs/s52_fid_TAG_{native,mjx_c6,mjx_c16} (TAG: all)
cd "$(git rev-parse --show-toplevel)"
OBJ=${1:-all}; shift; TAG=${TAG:-all}
[ $# -gt 0 ] || set -- gpu_vanilla_rl_7030=docs/results/gpu_s48/policies_vanilla
M=""; POL=()
for a in "$@"; do
  n=${a%%=*}; d=${a#*=}; M="$M${M:+,}$n"
  POL+=(--policy "$n=$d/robot_seed0.safetensors,$d/robot_seed1.safetensors,$d/robot_seed2.safetensors")
done
ev() {  # folder backend [--env KEY=VALUE]
  local o=$1 b=$2; shift 2
  local s=$(date +%s)
  .venv/bin/grasparl eval --methods "$M" "${POL[@]}" --patterns arc,oval,random_waypoint,random_action \
    --speed-ratios 0.1:0.5 --objects "$OBJ" --seeds 3 --episodes 5 --backend "$b" "$@" --resume --quiet \
    --out runs/s52_fid_${TAG}_$o 2>&1 | grep -v -i warp
  echo "$o wall=$(( $(date +%s) - s ))s"
}
ev native native
ev mjx_c6 mjx
ev mjx_c16 mjx --env max_contacts=16
