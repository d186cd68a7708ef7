# Session 26, CPU (native, 2 cores): session 15's protocol (the run seed, --seeds and --episodes of
# docs/results/cpu_s21/eval_mover_lr, so the same episodes) for the finetuned robots of
# grasparl_open_pads_warmup_3m.toml (GraspARL `open_pads` with a 1.5 M scripted warm-up;
# runs/s26_warmup/policies, not in git). The selected candidates were not evaluated (time).
cd "$(git rev-parse --show-toplevel)"
P=runs/s26_warmup/policies
.venv/bin/grasparl eval --methods grasparl_warmup \
  --policy grasparl_warmup=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s26_eval_grasparl
