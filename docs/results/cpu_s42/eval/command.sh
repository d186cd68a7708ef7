# Session 42, CPU (native, 2 cores): session 15's protocol (four test patterns, ten speed
# intervals, six objects, 5 episodes per slot, three seeds, run seed 0: the same episodes as
# docs/results/cpu_s41/eval and cpu_s22/eval) for the robots of grasparl_parts_ft_any_3m.toml
# (finetuned with SPEC's collision check) and of its branch finetuned with `open_pads` from the same
# selected robots and pool (runs/cpu_s42_ft_pads; README here); their policies are in ../policies.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s42/policies
pol() { echo $P/$1_seed0.safetensors,$P/$1_seed1.safetensors,$P/$1_seed2.safetensors; }
.venv/bin/grasparl eval --methods grasparl_parts_ft_any,grasparl_parts_ft_pads \
  --policy grasparl_parts_ft_any=$(pol grasparl_parts_ft_any) \
  --policy grasparl_parts_ft_pads=$(pol grasparl_parts_ft_pads) \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s42_cpu_eval
