# Session 41, CPU (native, 2 cores): command.sh's protocol and episodes for two of the three robot
# sets, on session 38's evaluation physics (solver 6 / 8, `--env`), to tell how much of vanilla
# RL's 0.939 (session 38) against 0.896 (this session) the evaluation's physics explains.
cd "$(git rev-parse --show-toplevel)"
P=${P:-runs/s41dl/runs/s41}
pol() { echo $P/$1/policies/robot_seed0.safetensors,$P/$1/policies/robot_seed1.safetensors,$P/$1/policies/robot_seed2.safetensors; }
.venv/bin/grasparl eval --methods gpu_vanilla_rl_9010,gpu_grasparl_parts_7030 \
  --policy gpu_vanilla_rl_9010=$(pol vanilla_rl_9010) \
  --policy gpu_grasparl_parts_7030=$(pol grasparl_parts_7030) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --env solver_iterations=6 --env ls_iterations=8 \
  --resume --out runs/s41_eval_68
