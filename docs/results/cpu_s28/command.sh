# Session 28, CPU (native, 2 cores): the headline comparison of issue 3 at SPEC §6's 50 episodes per
# slot (session 15's protocol had 5), at the speeds issue 3 asks about (intervals up to 0.5): the
# vanilla RL robots on GraspARL's schedule (session 22) and GraspARL `open_pads` (session 14), three
# training seeds each, the same episodes for both. 18,000 episodes per method.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s22/policies; O=docs/results/cpu_s14/policies
.venv/bin/grasparl eval --methods vanilla_rl_lowrate,grasparl_open_pads \
  --policy vanilla_rl_lowrate=$P/vanilla_rl_lowrate_seed0.safetensors,$P/vanilla_rl_lowrate_seed1.safetensors,$P/vanilla_rl_lowrate_seed2.safetensors \
  --policy grasparl_open_pads=$O/grasparl_open_pads_seed0.safetensors,$O/grasparl_open_pads_seed1.safetensors,$O/grasparl_open_pads_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:0.5 --objects all \
  --seeds 3 --episodes 50 --backend native --resume --out runs/s28_eval
