# Session 47, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../eval and ../../cpu_s46/eval_mixed) for the final robots of
# `grasparl train --config docs/results/cpu_s47/grasparl_fsp_half_scripted.toml --out runs/cpu_s47_half`
# (session 46's three-way mix with half the environments scripted), copied to ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s47/policies
.venv/bin/grasparl eval --methods grasparl_fsp_half_scripted \
  --policy grasparl_fsp_half_scripted=$P/half_seed0.safetensors,$P/half_seed1.safetensors,$P/half_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s47_cpu_eval_half
