"""Vanilla RL seed 0 on the tomato soup can, oval and arc at speed <= 0.2, 25 episodes per slot:
native MuJoCo against MJX (on this CPU), each argument one backend and its env settings:
    .venv/bin/python docs/results/cpu_s32/can_gap.py 'native={}' 'mjx={}' 'mjx={"solver_iterations": 20}'"""
import json, sys, time
import numpy as np
from safetensors import safe_open
from safetensors.numpy import load_file
from jax_env import movers, objects
from jax_env.backend import Backend
from jax_env.trainer import to_map
P = "docs/results/cpu_s22/policies/vanilla_rl_lowrate_seed0.safetensors"
md = safe_open(P, "np").metadata()
pol = to_map(load_file(P))
obj = objects.NAMES.index("tomato_soup_can")
slots = [(movers.PATTERN_ID[p], lo, lo + 0.1) for p in ("oval", "arc") for lo in (0.0, 0.1) for _ in range(25)]
for b, env in [(a, json.loads(e)) for a, e in (x.split("=", 1) for x in sys.argv[1:])]:
    t = time.time()
    be = Backend(json.dumps({"backend": b, "env": env}))
    r = json.loads(be.evaluate_policy(md["learner"], pol, 0, [obj] * len(slots), [s[0] for s in slots],
                                      [s[1] for s in slots], [s[2] for s in slots], md["env"]))
    print(b, env, {k: float(np.mean(v)) for k, v in r.items()}, f"{time.time() - t:.0f}s", flush=True)
