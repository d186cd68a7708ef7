# Session 49, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# ../../cpu_s48/eval and every CPU evaluation since session 41) for the final robots of
# `grasparl train --config docs/results/cpu_s49/grasparl_steer.toml --out runs/cpu_s49_steer`
# (session 48's residual run with the bends steering only, env.mover_base = "steer"), copied to
# ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s49/policies
.venv/bin/grasparl eval --methods grasparl_steer \
  --policy grasparl_steer=$P/steer_seed0.safetensors,$P/steer_seed1.safetensors,$P/steer_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s49_cpu_eval
