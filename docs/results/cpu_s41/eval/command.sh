# Session 41, CPU (native, 2 cores): session 15's protocol (the same --seeds, --episodes and run
# seed as docs/results/cpu_s22/eval, so the same episodes) on today's physics, for the vanilla RL
# robots of vanilla_rl_lowrate_3m.toml (session 22's run at today's defaults; runs/s41_cpu_vanilla,
# the policies also in ../policies) and for session 22's own robots (docs/results/cpu_s22/policies,
# trained at 6 / 8), so that training physics and evaluation physics are told apart.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s41/policies; Q=docs/results/cpu_s22/policies
.venv/bin/grasparl eval --methods vanilla_rl_lowrate_s41,vanilla_rl_lowrate_s22 \
  --policy vanilla_rl_lowrate_s41=$P/vanilla_rl_lowrate_seed0.safetensors,$P/vanilla_rl_lowrate_seed1.safetensors,$P/vanilla_rl_lowrate_seed2.safetensors \
  --policy vanilla_rl_lowrate_s22=$Q/vanilla_rl_lowrate_seed0.safetensors,$Q/vanilla_rl_lowrate_seed1.safetensors,$Q/vanilla_rl_lowrate_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s41_cpu_eval
