# Session 43, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../../cpu_s42/eval and ../../cpu_s41/eval) for the robots of grasparl_parts_pop_3m.toml
# (population-based finetuning, uniform draws) and of its two branches from the same selected
# robots and shared pool (branch_win_rate.toml, branch_repeat10.toml; README here); their
# policies are in ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s43/policies
pol() { echo $P/$1_seed0.safetensors,$P/$1_seed1.safetensors,$P/$1_seed2.safetensors; }
.venv/bin/grasparl eval --methods grasparl_parts_pop,grasparl_parts_pop_wr,grasparl_parts_pop_rep10 \
  --policy grasparl_parts_pop=$(pol grasparl_parts_pop) \
  --policy grasparl_parts_pop_wr=$(pol grasparl_parts_pop_wr) \
  --policy grasparl_parts_pop_rep10=$(pol grasparl_parts_pop_rep10) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s43_cpu_eval
