# Session 50, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../../cpu_s49/eval and every CPU and GPU evaluation since session 41) for the final robots of
# `grasparl train --config docs/results/cpu_s50/grasparl_residual_gpu_schedule.toml --out runs/cpu_s50_residual_gpu`
# (the GPU's residual config on native physics), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s50/policies
.venv/bin/grasparl eval --methods grasparl_residual_gpu_schedule \
  --policy grasparl_residual_gpu_schedule=$P/residual_gpu_seed0.safetensors,$P/residual_gpu_seed1.safetensors,$P/residual_gpu_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s50_cpu_eval
