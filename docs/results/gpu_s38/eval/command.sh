# Session 38, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/gpu_s33/eval and cpu_s22/eval) for the final robots (selected and finetuned, 3.01 M
# env steps per seed) of `bash docs/results/gpu_s38/gpu_s38.sh`, copied from the
# device's runs/s38/*/policies into P here (1.6 MB each; not kept in the repository). 363 s.
cd "$(git rev-parse --show-toplevel)"
P=${P:-runs/s38}
.venv/bin/grasparl eval --methods gpu_grasparl_open_pads,gpu_vanilla_rl \
  --policy gpu_grasparl_open_pads=$P/grasparl_open_pads/policies/robot_seed0.safetensors,$P/grasparl_open_pads/policies/robot_seed1.safetensors,$P/grasparl_open_pads/policies/robot_seed2.safetensors \
  --policy gpu_vanilla_rl=$P/vanilla_rl/policies/robot_seed0.safetensors,$P/vanilla_rl/policies/robot_seed1.safetensors,$P/vanilla_rl/policies/robot_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s38_eval
