# Session 54, CPU (native, 2 cores): session 15's protocol and episodes (as ../eval) for the final
# robots of `grasparl train --config docs/results/cpu_s54/vanilla_rl_s345.toml --out runs/cpu_s54_van345`
# (vanilla RL on GraspARL's schedule, training seeds 3-5), copied to ../policies_vanilla.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s54/policies_vanilla
.venv/bin/grasparl eval --methods vanilla_rl_lowrate_s345 \
  --policy vanilla_rl_lowrate_s345=$P/vanilla_seed3.safetensors,$P/vanilla_seed4.safetensors,$P/vanilla_seed5.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s54_cpu_eval_van345
