# Session 50, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/gpu_s41/eval to ../gpu_s48/eval) for the final robots of
# `D=docs/results/gpu_s49 TAG=s49 RUNS="grasparl_residual_s345 vanilla_rl_7030_s345" bash docs/results/gpu_s41/gpu_s41.sh`
# run in session 50 on one H100 (training seeds 3-5, selected and finetuned, 3.01 M env steps per
# seed), from the archives the device calls brought back (kept in ../policies and
# ../policies_vanilla; their files robot_seed0-2 hold training seeds 3-5).
cd "$(git rev-parse --show-toplevel)"
P=${P:-docs/results/gpu_s49}
pol() { echo $P/$1/robot_seed0.safetensors,$P/$1/robot_seed1.safetensors,$P/$1/robot_seed2.safetensors; }
.venv/bin/grasparl eval --methods gpu_grasparl_residual_s345,gpu_vanilla_rl_7030_s345 \
  --policy gpu_grasparl_residual_s345=$(pol policies) \
  --policy gpu_vanilla_rl_7030_s345=$(pol policies_vanilla) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s50_eval_gpu
