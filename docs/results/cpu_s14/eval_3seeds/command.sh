cd /work/main
H=docs/results/h100_s10/policies; S2=docs/results/cpu_s12/policies; N=runs/s14_open_pads/policies
.venv/bin/grasparl eval --methods grasparl,grasparl_open_pads,vanilla_rl,ukf_cp,dgrma \
  --policy grasparl=policies/grasparl/robot.safetensors,$H/grasparl.safetensors,$S2/grasparl_seed2.safetensors \
  --policy grasparl_open_pads=$N/robot_seed0.safetensors,$N/robot_seed1.safetensors,$N/robot_seed2.safetensors \
  --policy vanilla_rl=policies/vanilla_rl/robot.safetensors,$H/vanilla_rl.safetensors,$S2/vanilla_rl_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 1 --backend native --resume --out runs/s14_eval
