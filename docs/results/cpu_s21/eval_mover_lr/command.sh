# Session 21, CPU (native, 2 cores): session 15's protocol with the 3 M open_pads robots trained
# against a mover of its own learning rate, 1e-3 (docs/results/cpu_s21/grasparl_open_pads_mover_lr_3m.toml),
# beside the other robots (keep_better, on in this run, kept every seed's finetuned robot). The units of this session's first
# evaluation (runs/s21_eval_sel/units) are copied first, so --resume runs only the new methods' units.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s21/policies
mkdir -p runs/s21_eval_mlr/units && cp -n runs/s21_eval_sel/units/* runs/s21_eval_mlr/units/
.venv/bin/grasparl eval --methods grasparl_open_pads,grasparl_open_pads_mover_lr,grasparl_open_pads_mover_ent,vanilla_rl_3m,grasparl_open_pads_6m,vanilla_rl,ukf_cp,dgrma \
  --policy grasparl_open_pads=docs/results/cpu_s14/policies/grasparl_open_pads_seed0.safetensors,docs/results/cpu_s14/policies/grasparl_open_pads_seed1.safetensors,docs/results/cpu_s14/policies/grasparl_open_pads_seed2.safetensors \
  --policy grasparl_open_pads_mover_lr=$P/grasparl_open_pads_mover_lr_seed0.safetensors,$P/grasparl_open_pads_mover_lr_seed1.safetensors,$P/grasparl_open_pads_mover_lr_seed2.safetensors \
  --policy grasparl_open_pads_mover_ent=docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed0.safetensors,docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed1.safetensors,docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed2.safetensors \
  --policy vanilla_rl_3m=docs/results/cpu_s15/policies/vanilla_rl_3m_seed0.safetensors,docs/results/cpu_s15/policies/vanilla_rl_3m_seed1.safetensors,docs/results/cpu_s15/policies/vanilla_rl_3m_seed2.safetensors \
  --policy grasparl_open_pads_6m=docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed0.safetensors,docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed1.safetensors,docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed2.safetensors \
  --policy vanilla_rl=policies/vanilla_rl/robot.safetensors,docs/results/h100_s10/policies/vanilla_rl.safetensors,docs/results/cpu_s12/policies/vanilla_rl_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s21_eval_mlr
