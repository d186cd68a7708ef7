# Session 22, CPU (native, 2 cores): session 15's protocol (docs/results/cpu_s21/eval_mover_lr, the
# same --seeds, --episodes and run seed, so the same episodes) for the vanilla RL robots trained on
# GraspARL's schedule (docs/results/cpu_s22/vanilla_rl_lowrate_3m.toml: 2.7 M at 3e-4, selection,
# 0.3 M at 1e-4 against the scripted train movers), and their selected candidates (the robots
# before the tail: runs/s22_vlr/candidates, not in git; state.json's `selected` names them).
# results.csv holds these two methods' rows; tables.md sets them beside session 21's.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s22/policies; C=runs/s22_vlr/candidates
.venv/bin/grasparl eval --methods vanilla_rl_lowrate,vanilla_rl_lowrate_selected \
  --policy vanilla_rl_lowrate=$P/vanilla_rl_lowrate_seed0.safetensors,$P/vanilla_rl_lowrate_seed1.safetensors,$P/vanilla_rl_lowrate_seed2.safetensors \
  --policy vanilla_rl_lowrate_selected=$C/00000330/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s22_eval
