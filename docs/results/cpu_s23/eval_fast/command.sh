# Session 23, CPU (native, 2 cores): session 15's protocol (the run seed, --seeds and --episodes of
# docs/results/cpu_s21/eval_mover_lr, so the same episodes) for the robots of
# grasparl_open_pads_fast_mover_3m.toml (the learned mover's speed bound up to ratio 0.67): the
# selected candidates at 2.7 M env steps (runs/s23_fast/candidates, not in git) and, where the run
# got that far, the finetuned robots (METHODS=... to choose).
cd "$(git rev-parse --show-toplevel)"
C=runs/s23_fast/candidates; P=runs/s23_fast/policies
METHODS=${METHODS:-fast_mover_selected}
SEL="--policy fast_mover_selected=$C/00000330/seed0.safetensors,$C/00000330/seed1.safetensors,$C/00000330/seed2.safetensors"
FT="--policy fast_mover=$P/robot_seed0.safetensors,$P/robot_seed1.safetensors,$P/robot_seed2.safetensors"
case ",$METHODS," in *,fast_mover_selected,*) ;; *) SEL="" ;; esac
case ",$METHODS," in *,fast_mover,*) SEL="$SEL $FT" ;; esac
.venv/bin/grasparl eval --methods $METHODS $SEL \
  --patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all \
  --seeds 3 --episodes 5 --backend native --resume --out runs/s23_eval_${METHODS//,/+}
