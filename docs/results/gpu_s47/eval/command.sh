# Session 47, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/gpu_s41/eval to ../gpu_s45/eval) for the final robots of
# `D=docs/results/gpu_s47 TAG=s47 RUNS=grasparl_fsp_mixed bash docs/results/gpu_s41/gpu_s41.sh`
# (selected and finetuned, 3.01 M env steps per seed), from the archive the device calls brought
# back (kept in ../policies).
cd "$(git rev-parse --show-toplevel)"
P=${P:-docs/results/gpu_s47/policies}
.venv/bin/grasparl eval --methods gpu_grasparl_fsp_mixed \
  --policy gpu_grasparl_fsp_mixed=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s47_eval_gpu
