# Session 44, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../cpu_s43/eval and eval_p4) for the robots of the two branches of this folder
# (branch_p4_draw1.toml, branch_p4_draw2.toml: session 43's power-4 finetuning with draw seeds 1
# and 2), from runs/cpu_s44_p4_d1 and runs/cpu_s44_p4_d2, copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s44/policies
pol() { echo $P/$1_seed0.safetensors,$P/$1_seed1.safetensors,$P/$1_seed2.safetensors; }
.venv/bin/grasparl eval --methods grasparl_parts_pop_wr4_d1,grasparl_parts_pop_wr4_d2 \
  --policy grasparl_parts_pop_wr4_d1=$(pol grasparl_parts_pop_wr4_d1) \
  --policy grasparl_parts_pop_wr4_d2=$(pol grasparl_parts_pop_wr4_d2) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s44_cpu_eval
