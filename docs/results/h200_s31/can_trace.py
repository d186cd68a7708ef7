"""Vanilla RL seed 0 on the tomato soup can, the same episodes on both backends (native MuJoCo,
MJX on this CPU), through the recorder's own episode trace (`Backend.policy_trace`): which
episodes only one backend grasps, and how far the can tilts in them. Session 31:
.venv/bin/python docs/results/h200_s31/can_trace.py oval 12"""
import json, sys
import numpy as np
from safetensors import safe_open
from safetensors.numpy import load_file
from jax_env import movers, objects
from jax_env.backend import Backend
from jax_env.trainer import to_map
P = "docs/results/cpu_s22/policies/vanilla_rl_lowrate_seed0.safetensors"
md = safe_open(P, "np").metadata()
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
    # poses(), the last 2+1+4+3 = 10 columns: plate x, y, yaw, object quaternion (w, x, y, z), half extents
    qn, qm = tn[:n, -7:-3], tm[:n, -7:-3]
    tilt = lambda q: np.degrees(2 * np.arcsin(np.clip(np.hypot(q[:, 1], q[:, 2]), 0, 1)))
    # trace rows (Backend._rows, then poses()): t, the TCP position in the base frame (3), TCP yaw,
    # jaw opening, ...
    d = np.abs(tn[:n, 1:4] - tm[:n, 1:4]).max(1)
    k = int(np.argmax(d > 0.005)) if (d > 0.005).any() else None
    at = (f"the TCP paths first differ by > 5 mm at step {k}: tilt there native {tilt(qn)[k]:.1f}, mjx {tilt(qm)[k]:.1f}, "
          f"jaw opening native {tn[k, 5]:.3f}, mjx {tm[k, 5]:.3f}") if k is not None else "the TCP paths never differ by > 5 mm"
    print(f"seed {s}: native ok={okn} len {len(tn)}, mjx ok={okm} len {len(tm)}; {at}; "
          f"max tilt mjx {tilt(qm).max():.1f} (step {int(tilt(qm).argmax())}), native {tilt(qn).max():.1f}", flush=True)
