# Session 30, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed intervals,
# six objects, 5 episodes per slot; run seed 0, so the same episodes as docs/results/cpu_s24/ablation
# for training seeds 0 and 1) for the finetuned robots of ../grasparl_open_pads_p_out_3m.toml
# (p_out = -10; runs/s30_pout/policies, not in git). Two training seeds.
cd "$(git rev-parse --show-toplevel)"
P=runs/s30_pout/policies
.venv/bin/grasparl eval --methods grasparl_p_out \
  --policy grasparl_p_out=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 2 --episodes 5 --backend native --resume --out runs/s30_eval
