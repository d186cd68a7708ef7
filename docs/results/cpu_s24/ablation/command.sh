# Session 24, CPU (native, 2 cores): SPEC §6's ablation at equal steps, three training seeds per
# method, session 15's protocol (the run seed, --seeds and --episodes of sessions 20-23, so the same
# episodes): GraspARL (`open_pads`, session 14), w/o ADV (`no_adv` with open_pads, session 20: 3.0 M
# at 3e-4, no low-rate tail), w/o OGAR (session 23), w/o CC (session 24) and w/o ADV+OGAR = vanilla
# RL (session 22), all 3 M env steps per seed and, but for w/o ADV, on GraspARL's schedule.
# Only w/o CC is evaluated here. The other methods' units are those their sessions ran: unit files
# of runs/s22_eval and runs/s23_eval (not in git), and for GraspARL and w/o ADV the rows of
# docs/results/cpu_s21/eval_mover_lr and cpu_s20/eval_no_adv, split into unit files (without the
# timing record, so the report gives no device or time for them). `eval --resume` reuses a unit
# after checking its rows (method, seed, pattern, episode count).
cd "$(git rev-parse --show-toplevel)"
PROTO="--patterns arc,oval,random_waypoint,random_action --speed-ratios 0.1:1.0 --objects all --seeds 3 --episodes 5 --backend native"
pol() { echo "--policy $1=$2_seed0.safetensors,$2_seed1.safetensors,$2_seed2.safetensors"; }
G=$(pol grasparl_open_pads docs/results/cpu_s14/policies/grasparl_open_pads)
A=$(pol no_adv_open_pads docs/results/cpu_s20/policies/no_adv_open_pads)
O=$(pol no_ogar_3m docs/results/cpu_s23/policies/no_ogar_3m)
V=$(pol vanilla_rl_lowrate docs/results/cpu_s22/policies/vanilla_rl_lowrate)
C="--policy no_cc_3m=runs/s24_nocc/policies/robot_seed0.safetensors,runs/s24_nocc/policies/robot_seed1.safetensors,runs/s24_nocc/policies/robot_seed2.safetensors"
OUT=runs/s24_ablation
mkdir -p $OUT/units
for m in "runs/s23_eval/units/no_ogar_3m" "runs/s22_eval/units/vanilla_rl_lowrate"; do
  cp -n $m.seed* $OUT/units/
done
python3 - "$OUT/units" <<'PY'
import csv, gzip, sys
out = sys.argv[1]
for path, method in [("docs/results/cpu_s21/eval_mover_lr/results.csv.gz", "grasparl_open_pads"),
                     ("docs/results/cpu_s20/eval_no_adv/results.csv.gz", "no_adv_open_pads")]:
    units = {}
    with gzip.open(path, "rt", newline="") as f:
        r = csv.reader(f)
        head = next(r)
        for row in r:
            if row[0] == method:
                units.setdefault((row[1], row[2]), []).append(row)
    for (seed, pattern), rows in units.items():
        with open(f"{out}/{method}.seed{seed}.{pattern}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(head)
            w.writerows(rows)
PY
.venv/bin/grasparl eval --methods grasparl_open_pads,no_adv_open_pads,no_ogar_3m,no_cc_3m,vanilla_rl_lowrate \
  $G $A $O $C $V $PROTO --resume --out $OUT
