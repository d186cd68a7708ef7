# Session 43, CPU (native, 2 cores): ../eval/command.sh's protocol and episodes for the robots of
# the third branch, branch_win_rate_p4.toml (win-rate draws with pool.win_rate_power = 4).
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s43/policies
.venv/bin/grasparl eval --methods grasparl_parts_pop_wr4 \
  --policy grasparl_parts_pop_wr4=$P/grasparl_parts_pop_wr4_seed0.safetensors,$P/grasparl_parts_pop_wr4_seed1.safetensors,$P/grasparl_parts_pop_wr4_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s43_cpu_eval_p4
