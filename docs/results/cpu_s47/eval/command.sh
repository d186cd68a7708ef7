# Session 47, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../cpu_s43/eval to ../cpu_s46/eval_mixed) for the final robots of
# `grasparl train --config docs/results/cpu_s47/no_adv_parts_3m.toml --out runs/cpu_s47_noadv`
# (w/o ADV: OGAR with every environment on the scripted train patterns), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s47/policies
.venv/bin/grasparl eval --methods no_adv_parts \
  --policy no_adv_parts=$P/no_adv_seed0.safetensors,$P/no_adv_seed1.safetensors,$P/no_adv_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s47_cpu_eval_noadv
