# Session 20, CPU (native, 2 cores): session 15's protocol with the w/o ADV robots of the open_pads
# variant (OGAR, collision_rule = "open_pads", scripted train movers, 3 M env steps;
# docs/results/cpu_s20/no_adv_open_pads_3m.toml), beside the 3 M open_pads, mover-entropy and
# vanilla-RL robots. The units of eval_mover_ent's run (runs/s20_eval/units) are copied first, so
# --resume runs only the new method's units.
cd "$(git rev-parse --show-toplevel)"
OP=docs/results/cpu_s14/policies; V=docs/results/cpu_s15/policies; MP=docs/results/cpu_s19/policies; E=docs/results/cpu_s20/policies
mkdir -p runs/s20_eval_na/units && cp -n runs/s20_eval/units/* runs/s20_eval_na/units/
.venv/bin/grasparl eval --methods grasparl_open_pads,no_adv_open_pads,grasparl_open_pads_mover_ent,grasparl_open_pads_mover_penalty,vanilla_rl_3m,ukf_cp,dgrma \
  --policy grasparl_open_pads=$OP/grasparl_open_pads_seed0.safetensors,$OP/grasparl_open_pads_seed1.safetensors,$OP/grasparl_open_pads_seed2.safetensors \
  --policy no_adv_open_pads=$E/no_adv_open_pads_seed0.safetensors,$E/no_adv_open_pads_seed1.safetensors,$E/no_adv_open_pads_seed2.safetensors \
  --policy grasparl_open_pads_mover_ent=$E/grasparl_open_pads_mover_ent_seed0.safetensors,$E/grasparl_open_pads_mover_ent_seed1.safetensors,$E/grasparl_open_pads_mover_ent_seed2.safetensors \
  --policy grasparl_open_pads_mover_penalty=$MP/grasparl_open_pads_mover_penalty_seed0.safetensors,$MP/grasparl_open_pads_mover_penalty_seed1.safetensors,$MP/grasparl_open_pads_mover_penalty_seed2.safetensors \
  --policy vanilla_rl_3m=$V/vanilla_rl_3m_seed0.safetensors,$V/vanilla_rl_3m_seed1.safetensors,$V/vanilla_rl_3m_seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s20_eval_na
