# Session 48, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as ../eval,
# ../../cpu_s47/eval and every CPU evaluation since session 41) for the final robots of
# `grasparl train --config docs/results/cpu_s48/grasparl_residual_frozen.toml --out runs/cpu_s48_frozen`
# (the residual run's control: its mover never learns), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s48/policies
.venv/bin/grasparl eval --methods grasparl_residual_frozen \
  --policy grasparl_residual_frozen=$P/frozen_seed0.safetensors,$P/frozen_seed1.safetensors,$P/frozen_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s48_cpu_eval_frozen
