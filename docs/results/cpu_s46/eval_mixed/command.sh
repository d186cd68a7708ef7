# Session 46, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../cpu_s43/eval to ../cpu_s45/eval and ../eval_plans) for the final robots of
# `grasparl train --config docs/results/cpu_s46/grasparl_fsp_mixed.toml --out runs/cpu_s46_mixed`
# (session 45's fictitious self-play run with a third of the environments on the scripted train
# patterns), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s46/policies
.venv/bin/grasparl eval --methods grasparl_fsp_mixed \
  --policy grasparl_fsp_mixed=$P/mixed_seed0.safetensors,$P/mixed_seed1.safetensors,$P/mixed_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s46_cpu_eval_mixed
