# Session 23, CPU (native, 2 cores): session 15's protocol (docs/results/cpu_s21/eval_mover_lr, the
# same --seeds, --episodes and run seed, so the same episodes) for the w/o OGAR robots trained on
# GraspARL's schedule (docs/results/cpu_s23/no_ogar_3m.toml: 2.7 M at 3e-4 against a zero-sum
# mover, selection, 0.3 M at 1e-4 against its pool), and their selected candidates (the robots
# before finetuning: runs/s23_noogar/candidates, not in git; state.json's `selected` names them).
# results.csv holds these two methods' rows; tables.md sets them beside sessions 21-22's.
cd "$(git rev-parse --show-toplevel)"
P=docs/results/cpu_s23/policies; C=runs/s23_noogar/candidates
.venv/bin/grasparl eval --methods no_ogar_3m,no_ogar_3m_selected \
  --policy no_ogar_3m=$P/no_ogar_3m_seed0.safetensors,$P/no_ogar_3m_seed1.safetensors,$P/no_ogar_3m_seed2.safetensors \
  --policy no_ogar_3m_selected=$C/00000330/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s23_eval
