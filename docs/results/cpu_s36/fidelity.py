"""Session 36 (issue 2): does capping MJX's contacts (`env.max_contacts`) change the physics a
policy meets? Session 11's check (there with the H100-trained policy; here, by default, the
shipped vanilla RL policy): per object, speed intervals ending 0.1 / 0.3 / 0.5, the four test
patterns, 16 episodes each (192), on MJX (this CPU) at each cap and on native MuJoCo; success and
fall-offs per setting. (Written before `grasparl eval --env` existed, which now runs such a check
on the protocol's own episodes, e.g. `--env max_contacts=16 --backend mjx`.)

usage: .venv/bin/python docs/results/cpu_s36/fidelity.py [POLICY] [OBJECTS] [SETTINGS]
       (defaults: policies/vanilla_rl/robot.safetensors rubiks_cube 0,16,native; a setting is
       `native`, a cap N (MJX, the config's solver) or N/ITER/LS (MJX, that solver too))
"""
from __future__ import annotations

import json
import sys
import time

from jax_env.cpu import configure_cpu

configure_cpu()

from safetensors import safe_open  # noqa: E402
from safetensors.numpy import load_file  # noqa: E402

from jax_env import objects  # noqa: E402
from jax_env.backend import Backend  # noqa: E402
from jax_env.trainer import to_map  # noqa: E402
from jax_env.config import TEST_PATTERNS, PATTERNS  # noqa: E402

policy = sys.argv[1] if len(sys.argv) > 1 else "policies/vanilla_rl/robot.safetensors"
names = (sys.argv[2] if len(sys.argv) > 2 else "rubiks_cube").split(",")
caps = (sys.argv[3] if len(sys.argv) > 3 else "0,16,native").split(",")
meta = safe_open(policy, "np").metadata()
tensors = to_map(load_file(policy))  # the (name, dtype, shape, bytes) rows Rust passes
slots = [(objects.NAMES.index(o), PATTERNS.index(p), hi - 0.1, hi)
         for o in names for p in TEST_PATTERNS for hi in (0.1, 0.3, 0.5) for _ in range(16)]
obj, pat, lo, hi = (list(x) for x in zip(*slots))
for cap in caps:
    if cap == "native":
        cfg = {"backend": "native"}
    else:
        n, *solver = (int(x) for x in cap.split("/"))
        env = {"max_contacts": n} | ({"solver_iterations": solver[0], "ls_iterations": solver[1]} if solver else {})
        cfg = {"backend": "mjx", "env": env}
    b = Backend(json.dumps(cfg))
    t0 = time.perf_counter()
    r = json.loads(b.evaluate_policy(meta["learner"], tensors, 0, obj, pat, lo, hi, meta["env"]))
    n = len(r["success"])
    print(json.dumps({"setting": cap, "objects": names, "episodes": n, "success": sum(r["success"]) / n,
                      "fell": sum(r["fell"]), "collided": sum(r["collided"]),
                      "mean_length": sum(r["length"]) / n, "seconds": round(time.perf_counter() - t0, 1)}),
          flush=True)
