"""Session 40 (issue 3): does a robot that times out hover in the object's box? OGAR pays
R_b + P_time = +0.095 per step while the gripper centre is inside the box, so a robot can settle
there instead of grasping. For each policy and object: the test patterns at speed intervals
ending 0.1 / 0.3 / 0.5, 16 episodes each (192 per object; `fidelity_env.py`'s episodes), native
MuJoCo; per episode that times out (300 steps, no success, no fall), the share of its steps with
the gripper centre in the box, in all and over its last 100 steps, and with the gripper closed.

usage: .venv/bin/python docs/results/cpu_s40/hover.py OBJECTS POLICY [POLICY ...]
"""
from __future__ import annotations

import contextlib
import json
import sys
import time

from jax_env.cpu import configure_cpu

configure_cpu()
with contextlib.redirect_stdout(sys.stderr):  # MJX prints its optional Warp backend's failed import to stdout
    import mujoco.mjx  # noqa: E402, F401

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from safetensors import safe_open  # noqa: E402
from safetensors.numpy import load_file  # noqa: E402

from jax_env import learner, objects, selfplay  # noqa: E402
from jax_env.backend import Backend  # noqa: E402
from jax_env.config import PATTERNS, TEST_PATTERNS  # noqa: E402
from jax_env.trainer import to_map  # noqa: E402


def trace(b: Backend, meta: dict, tensors: dict, obj: list, pat: list, lo: list, hi: list,
          fields: dict | None = None) -> tuple:
    """Roll a policy out on evaluate_policy's episodes (seed 0); returns the outcomes (finished,
    success, length, collided, fell) and, per name of `fields` (a function of the game state),
    its value on every step while the episode lives, stacked to [episodes, steps, ...]."""
    robot = b._policy(meta["learner"], tensors)
    reading = b._reading(meta["env"])
    env = b.env
    cells = env.cells(len(obj), obj=obj, pattern=pat, ratio=(lo, hi))
    s = env.reset(jax.random.key(0), cells=cells)  # evaluate_policy's episodes (seed 0)
    key = jax.random.fold_in(jax.random.key(0), 7)
    act, book = selfplay.stepwise_eval_fns(env, reading)
    n = len(obj)
    rc = learner.init_carry(robot.cfg, s.game.obs_robot.shape[-1], n)
    f = jnp.zeros(n, bool)
    done, acc = jnp.ones(n, bool), (f, f, jnp.zeros(n, jnp.int32), f, f)
    fields = fields or {}
    seen = {name: [] for name in fields}
    for k in jax.random.split(key, env.cfg.max_steps):
        live = ~np.asarray(acc[0])
        rc, a = act(robot, rc, s.game, done, k)
        s = env.step(s, a)
        # the step's state before any auto-reset is what the live slots' rewards saw
        for name, fn in fields.items():
            v = np.asarray(fn(s.game))
            seen[name].append(v & live.reshape((n,) + (1,) * (v.ndim - 1)))
        done, acc = book(acc, s.game, s.final_t)
        if bool(np.asarray(acc[0]).all()):
            break
    finished, success, length, coll, fell = (np.asarray(x) for x in acc)
    length = np.where(finished, length, env.cfg.max_steps)
    return (finished, success, length, coll, fell), {name: np.stack(v, 1) for name, v in seen.items()}


def hover(b: Backend, meta: dict, tensors: dict, obj: list, pat: list, lo: list, hi: list) -> dict:
    (finished, success, length, coll, fell), seen = trace(
        b, meta, tensors, obj, pat, lo, hi,
        {"in_box": lambda g: g.in_box, "closed": lambda g: g.closed_for > 0})
    ib, cl = seen["in_box"], seen["closed"]
    out = (~success) & (~fell) & (length >= b.env.cfg.max_steps)
    rows = np.nonzero(out)[0]
    frac = lambda m, i, a=0: float(m[i, a:].mean()) if m.shape[1] > a else 0.0
    return {"episodes": len(obj), "success": float(success.mean()), "fell": int(fell.sum()), "timeouts": int(out.sum()),
            "timeout_in_box": [round(frac(ib, i), 2) for i in rows],
            "timeout_in_box_last100": [round(frac(ib, i, ib.shape[1] - 100), 2) for i in rows],
            "timeout_closed": [round(frac(cl, i), 2) for i in rows],
            "success_mean_in_box": float(ib[success].sum() / max(1, length[success].sum()))}


def main(measure=hover, usage: str = __doc__) -> None:
    """Runs `measure` (hover, or another function of trace's arguments) for each policy and object
    of the command line and prints one JSON line each."""
    if len(sys.argv) < 3:
        raise SystemExit(usage)
    names, policies = sys.argv[1].split(","), sys.argv[2:]
    if names == ["all"]:
        names = list(objects.NAMES)
    b = Backend(json.dumps({"backend": "native"}))
    for policy in policies:
        meta = safe_open(policy, "np").metadata()
        tensors = to_map(load_file(policy))
        for o in names:
            slots = [(objects.NAMES.index(o), PATTERNS.index(p), h - 0.1, h)
                     for p in TEST_PATTERNS for h in (0.1, 0.3, 0.5) for _ in range(16)]
            obj, pat, lo, hi = (list(x) for x in zip(*slots))
            t0 = time.perf_counter()
            r = measure(b, meta, tensors, obj, pat, lo, hi)
            print(json.dumps({"policy": policy, "object": o, **r, "seconds": round(time.perf_counter() - t0, 1)}), flush=True)


if __name__ == "__main__":
    main()
