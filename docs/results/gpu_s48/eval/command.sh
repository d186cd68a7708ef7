# Session 49, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/gpu_s41/eval to ../gpu_s47/eval) for the final robots of
# `D=docs/results/gpu_s48 TAG=s48 RUNS="grasparl_residual vanilla_rl_7030" bash docs/results/gpu_s41/gpu_s41.sh`
# run in session 49 on one H200 (selected and finetuned, 3.01 M env steps per seed), from the
# archives the device calls brought back (kept in ../policies and ../policies_vanilla).
cd "$(git rev-parse --show-toplevel)"
P=${P:-docs/results/gpu_s48}
pol() { echo $P/$1/robot_seed0.safetensors,$P/$1/robot_seed1.safetensors,$P/$1/robot_seed2.safetensors; }
.venv/bin/grasparl eval --methods gpu_grasparl_residual,gpu_vanilla_rl_7030_s49 \
  --policy gpu_grasparl_residual=$(pol policies) \
  --policy gpu_vanilla_rl_7030_s49=$(pol policies_vanilla) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s49_eval_gpu
