# Session 45, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../cpu_s43/eval and ../cpu_s44/eval) for the final robots of
# `grasparl train --config docs/results/cpu_s45/grasparl_parts_pop_fsp.toml --out runs/cpu_s45_fsp`
# (fictitious self-play in the training phase, then session 43's uniform shared-pool finetuning),
# copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s45/policies
.venv/bin/grasparl eval --methods grasparl_parts_pop_fsp \
  --policy grasparl_parts_pop_fsp=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s45_cpu_eval
