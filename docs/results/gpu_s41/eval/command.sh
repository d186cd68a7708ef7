# Session 41, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/gpu_s38/eval, gpu_s33/eval and cpu_s22/eval) for the final robots of
# `bash docs/results/gpu_s41/gpu_s41.sh` (selected and finetuned, 3.01 M env steps per seed),
# from the archives the device call brought back, unpacked into P here.
cd "$(git rev-parse --show-toplevel)"
P=${P:-runs/s41dl/runs/s41}
pol() { echo $P/$1/policies/robot_seed0.safetensors,$P/$1/policies/robot_seed1.safetensors,$P/$1/policies/robot_seed2.safetensors; }
.venv/bin/grasparl eval --methods gpu_vanilla_rl_9010,gpu_vanilla_rl_7030,gpu_grasparl_parts_7030 \
  --policy gpu_vanilla_rl_9010=$(pol vanilla_rl_9010) \
  --policy gpu_vanilla_rl_7030=$(pol vanilla_rl_7030) \
  --policy gpu_grasparl_parts_7030=$(pol grasparl_parts_7030) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s41_eval
