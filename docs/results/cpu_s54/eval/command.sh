# Session 54, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../../cpu_s48's and every CPU and GPU evaluation since session 41) for the final robots of
# `grasparl train --config docs/results/cpu_s54/grasparl_residual_s345.toml --out runs/cpu_s54_s345`
# (session 48's residual run on training seeds 3-5), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s54/policies
.venv/bin/grasparl eval --methods grasparl_residual_s345 \
  --policy grasparl_residual_s345=$P/residual_seed3.safetensors,$P/residual_seed4.safetensors,$P/residual_seed5.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s54_cpu_eval_s345
