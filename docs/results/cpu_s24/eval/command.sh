# Session 24, CPU (native, 2 cores): session 15's protocol (the run seed, --seeds and --episodes of
# docs/results/cpu_s21/eval_mover_lr, so the same episodes) for the robots of
# grasparl_open_pads_heading_mover_3m.toml (a learned mover that picks only the plate's heading):
# the finetuned robots (runs/s24_heading/policies) and the selected candidates at 2.7 M env
# steps (the robots before finetuning: runs/s24_heading/candidates, not in git; state.json's
# `selected` names them).
cd "$(git rev-parse --show-toplevel)"
P=runs/s24_heading/policies; C=runs/s24_heading/candidates
.venv/bin/grasparl eval --methods heading_mover,heading_mover_selected \
  --policy heading_mover=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --policy heading_mover_selected=$C/00000330/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s24_eval
