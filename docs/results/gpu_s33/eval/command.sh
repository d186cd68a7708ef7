# Session 33, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/cpu_s22/eval and cpu_s14) for the GPU-trained robots of iteration 64 (2.10 M env
# steps per seed) of gpu_s33_train.sh's runs, copied from runs/s33/*/candidates/00000064 of the
# device into candidates_2.1m/ here (not kept in the repository).
cd "$(git rev-parse --show-toplevel)"
P=docs/results/gpu_s33/candidates_2.1m
.venv/bin/grasparl eval --methods gpu_grasparl_open_pads,gpu_vanilla_rl \
  --policy gpu_grasparl_open_pads=$P/grasparl_open_pads_seed0.safetensors,$P/grasparl_open_pads_seed1.safetensors,$P/grasparl_open_pads_seed2.safetensors \
  --policy gpu_vanilla_rl=$P/vanilla_rl_seed0.safetensors,$P/vanilla_rl_seed1.safetensors,$P/vanilla_rl_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s33_eval
