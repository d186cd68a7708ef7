# Session 52, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../../cpu_s50/eval and every CPU and GPU evaluation since session 41) for the final robots of
# `grasparl train --config docs/results/cpu_s51/grasparl_residual_r10.toml --out runs/cpu_s51_r10`
# (session 48's residual run with mover_residual 1.0), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s51/policies
.venv/bin/grasparl eval --methods grasparl_residual_r10 \
  --policy grasparl_residual_r10=$P/residual_r10_seed0.safetensors,$P/residual_r10_seed1.safetensors,$P/residual_r10_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s52_cpu_eval_r10
