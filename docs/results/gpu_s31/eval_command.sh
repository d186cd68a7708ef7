# Session 31, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/cpu_s22/eval and cpu_s24/ablation) for the GPU-trained robots of
# grasparl_open_pads_8m.toml and vanilla_rl_8m.toml (policies/ beside this file).
cd "$(git rev-parse --show-toplevel)"
P=docs/results/gpu_s31/policies
.venv/bin/grasparl eval --methods gpu_grasparl_open_pads,gpu_vanilla_rl \
  --policy gpu_grasparl_open_pads=$P/grasparl_open_pads_seed0.safetensors,$P/grasparl_open_pads_seed1.safetensors,$P/grasparl_open_pads_seed2.safetensors \
  --policy gpu_vanilla_rl=$P/vanilla_rl_seed0.safetensors,$P/vanilla_rl_seed1.safetensors,$P/vanilla_rl_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s31_eval
