# Session 21, CPU (native, 2 cores): does finetuning help on the test patterns? Session 15's
# protocol with each seed's *selected* candidate (the robot before finetuning) of the 3 M
# open_pads run (session 14), the 6 M one (session 17) and the mover-entropy one (session 20),
# beside their finetuned robots. The candidates are in those runs' folders on the development
# machine (runs/*/candidates, not in git: 1.6 MB each); state.json's `selected` names them.
# The units of session 20's evaluation (runs/s20_eval_na/units) are copied first, so --resume
# runs only the new methods' units.
cd "$(git rev-parse --show-toplevel)"
C14=runs/s14_open_pads/candidates; C17=runs/s17_open_pads_6m/candidates; C20=runs/s20_ent/candidates
mkdir -p runs/s21_eval_sel/units && cp -n runs/s20_eval_na/units/* runs/s21_eval_sel/units/
.venv/bin/grasparl eval --methods grasparl_open_pads,grasparl_open_pads_selected,grasparl_open_pads_6m,grasparl_open_pads_6m_selected,grasparl_open_pads_mover_ent,grasparl_open_pads_mover_ent_selected,vanilla_rl_3m,vanilla_rl \
  --policy grasparl_open_pads=docs/results/cpu_s14/policies/grasparl_open_pads_seed0.safetensors,docs/results/cpu_s14/policies/grasparl_open_pads_seed1.safetensors,docs/results/cpu_s14/policies/grasparl_open_pads_seed2.safetensors \
  --policy grasparl_open_pads_selected=$C14/00000330/seed0.safetensors,$C14/00000240/seed1.safetensors,$C14/00000330/seed2.safetensors \
  --policy grasparl_open_pads_6m=docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed0.safetensors,docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed1.safetensors,docs/results/cpu_s19/policies/grasparl_open_pads_6m_seed2.safetensors \
  --policy grasparl_open_pads_6m_selected=$C17/00000660/seed0.safetensors,$C17/00000600/seed1.safetensors,$C17/00000600/seed2.safetensors \
  --policy grasparl_open_pads_mover_ent=docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed0.safetensors,docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed1.safetensors,docs/results/cpu_s20/policies/grasparl_open_pads_mover_ent_seed2.safetensors \
  --policy grasparl_open_pads_mover_ent_selected=$C20/00000330/seed0.safetensors,$C20/00000330/seed1.safetensors,$C20/00000330/seed2.safetensors \
  --policy vanilla_rl_3m=docs/results/cpu_s15/policies/vanilla_rl_3m_seed0.safetensors,docs/results/cpu_s15/policies/vanilla_rl_3m_seed1.safetensors,docs/results/cpu_s15/policies/vanilla_rl_3m_seed2.safetensors \
  --policy vanilla_rl=policies/vanilla_rl/robot.safetensors,docs/results/h100_s10/policies/vanilla_rl.safetensors,docs/results/cpu_s12/policies/vanilla_rl_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s21_eval_sel
