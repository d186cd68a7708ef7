# Session 26, CPU (native, 2 cores): session 15's protocol (the run seed, --seeds and --episodes of
# docs/results/cpu_s21/eval_mover_lr, so the same episodes) for the robots of
# no_ogar_warmup_3m.toml (w/o OGAR with a 1.5 M scripted warm-up, schedule.warmup_env_steps): the
# finetuned robots (runs/s26_noogar_warmup/policies) and the selected candidates (the robots
# before finetuning: runs/s26_noogar_warmup/candidates, not in git; state.json's `selected` names
# them: 2.7 M in every seed).
cd "$(git rev-parse --show-toplevel)"
P=runs/s26_noogar_warmup/policies; C=runs/s26_noogar_warmup/candidates
.venv/bin/grasparl eval --methods no_ogar_warmup,no_ogar_warmup_selected \
  --policy no_ogar_warmup=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --policy no_ogar_warmup_selected=$C/00000330/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s26_eval
