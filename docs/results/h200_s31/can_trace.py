"""Vanilla RL seed 0 on the tomato soup can, the same episodes on both backends (native MuJoCo,
MJX on this CPU), through the recorder's own episode trace (`Backend.policy_trace`): which
episodes only one backend grasps, and how far the can tilts in them. Session 31:
.venv/bin/python docs/results/h200_s31/can_trace.py oval 12"""
import json, sys
import numpy as np
from safetensors.numpy import load_file
from safetensors import safe_open
from jax_env.backend import Backend
from jax_env import objects, movers
P = "docs/results/cpu_s22/policies/vanilla_rl_lowrate_seed0.safetensors"
md = safe_open(P, "np").metadata()
from jax_env.trainer import to_map
pol = to_map(load_file(P))
obj = objects.NAMES.index("tomato_soup_can"); pat = movers.PATTERN_ID[sys.argv[1]]
seeds = range(int(sys.argv[2]))
out = {}
for b in ("native", "mjx"):
    be = Backend(json.dumps({"backend": b}))
    out[b] = [be.policy_trace(md["learner"], pol, s, obj, pat, 0.0, 0.2, md["env"]) for s in seeds]
    print(b, "success", [int(ok) for _, ok in out[b]], flush=True)
for s in seeds:
    (tn, okn), (tm, okm) = out["native"][s], out["mjx"][s]
    if okn == okm: continue
    tn, tm = np.array(tn), np.array(tm)
    n = min(len(tn), len(tm))
    # poses: the last 3+1+4+3 = 11 columns: plate x, y, yaw, quat(4), half(3)
    qn, qm = tn[:n, -7:-3], tm[:n, -7:-3]
    tilt = lambda q: np.degrees(2 * np.arcsin(np.clip(np.hypot(q[:, 1], q[:, 2]), 0, 1)))
    d = np.abs(tn[:n, 1:4] - tm[:n, 1:4]).max(1)  # robot obs[:3]: tcp relative to the object
    k = int(np.argmax(d > 0.005)) if (d > 0.005).any() else -1
    print(f"seed {s}: native ok={okn} len {len(tn)}, mjx ok={okm} len {len(tm)}; first step tcp-object differs >5 mm: {k}; "
          f"tilt at that step native {tilt(qn)[k]:.1f} mjx {tilt(qm)[k]:.1f}; max tilt mjx {tilt(qm).max():.1f} (step {int(tilt(qm).argmax())}), native {tilt(qn).max():.1f}; "
          f"tcp rel obj at k (native) {np.round(tn[k,1:4],3).tolist()} grip {np.round(tn[k,5],3)}; mjx {np.round(tm[k,1:4],3).tolist()} grip {np.round(tm[k,5],3)}", flush=True)
