# Session 46, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../cpu_s43/eval to ../cpu_s45/eval) for the final robots of
# `grasparl train --config docs/results/cpu_s46/grasparl_fsp_mover_plans.toml --out runs/cpu_s46_plans`
# (session 45's fictitious self-play run with a mover at mover_gamma 0.99, charged r_success for
# every grasp and every fall), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s46/policies
.venv/bin/grasparl eval --methods grasparl_fsp_mover_plans \
  --policy grasparl_fsp_mover_plans=$P/plans_seed0.safetensors,$P/plans_seed1.safetensors,$P/plans_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s46_cpu_eval
