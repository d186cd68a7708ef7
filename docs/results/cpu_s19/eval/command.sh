# Session 19, CPU (native, 2 cores): session 15's three-seed protocol at 5 episodes per slot with
# the 6 M open_pads robots (session 17's run, finished in session 19) beside the 6 M and 3 M
# policies evaluated before. Session 16's units (runs/s16_eval/units) are copied into the run
# folder first: a unit's episodes depend only on the run seed, the seed index and the pattern, and
# its policy on the seed index, so --resume runs only the new method's units.
cd "$(git rev-parse --show-toplevel)"
H=docs/results/h100_s10/policies; S2=docs/results/cpu_s12/policies; OP=docs/results/cpu_s14/policies
V=docs/results/cpu_s15/policies; OP6=docs/results/cpu_s19/policies
mkdir -p runs/s19_eval/units && cp -n runs/s16_eval/units/* runs/s19_eval/units/
.venv/bin/grasparl eval --methods grasparl,grasparl_open_pads,grasparl_open_pads_6m,vanilla_rl,vanilla_rl_3m,ukf_cp,dgrma \
  --policy grasparl=policies/grasparl/robot.safetensors,$H/grasparl.safetensors,$S2/grasparl_seed2.safetensors \
  --policy grasparl_open_pads=$OP/grasparl_open_pads_seed0.safetensors,$OP/grasparl_open_pads_seed1.safetensors,$OP/grasparl_open_pads_seed2.safetensors \
  --policy grasparl_open_pads_6m=$OP6/grasparl_open_pads_6m_seed0.safetensors,$OP6/grasparl_open_pads_6m_seed1.safetensors,$OP6/grasparl_open_pads_6m_seed2.safetensors \
  --policy vanilla_rl=policies/vanilla_rl/robot.safetensors,$H/vanilla_rl.safetensors,$S2/vanilla_rl_seed2.safetensors \
  --policy vanilla_rl_3m=$V/vanilla_rl_3m_seed0.safetensors,$V/vanilla_rl_3m_seed1.safetensors,$V/vanilla_rl_3m_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s19_eval
