# Session 25, CPU (native, 2 cores): session 15's protocol (the run seed, --seeds and --episodes of
# docs/results/cpu_s21/eval_mover_lr, so the same episodes) for the robots of
# grasparl_open_pads_mixed_3m.toml (the mixed opponent, run.scripted_share = 0.5): the finetuned
# robots (runs/s25_mixed/policies) and the selected candidates (the robots
# before finetuning: runs/s25_mixed/candidates, not in git; state.json's `selected` names them:
# seed 0's at 1.97 M, seeds 1 and 2's at 2.7 M).
cd "$(git rev-parse --show-toplevel)"
P=runs/s25_mixed/policies; C=runs/s25_mixed/candidates
.venv/bin/grasparl eval --methods mixed_opponent,mixed_opponent_selected \
  --policy mixed_opponent=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --policy mixed_opponent_selected=$C/00000240/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s25_eval
