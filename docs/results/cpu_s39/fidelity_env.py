"""Session 39 (issue 2): session 36's fidelity check (`../cpu_s36/fidelity.py`) for any `[env]`
physics setting: per object, the four test patterns at speed intervals ending 0.1 / 0.3 / 0.5, 16
episodes each (192 per object), the same episodes for every setting; success, fall-offs and
collisions per setting.

With POLICY `oracle`: the scripted oracle grasp (`grasparl env-check`'s) instead, session 5's
check of a physics setting: each object from a still plate, on a line at speed ratio 0.2 and on a
circle at 0.4, three episodes each (18 per motion).

usage: .venv/bin/python docs/results/cpu_s39/fidelity_env.py POLICY|oracle OBJECTS SETTING [SETTING ...]
       a setting is BACKEND[:KEY=VALUE,...] with BACKEND `mjx` or `native` and `[env]` keys, e.g.
       `native`, `mjx`, `mjx:substeps=8`, `mjx:solver_iterations=4,ls_iterations=4`; OBJECTS a
       comma list or `all`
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

from safetensors import safe_open  # noqa: E402
from safetensors.numpy import load_file  # noqa: E402

from jax_env import objects  # noqa: E402
from jax_env.backend import Backend  # noqa: E402
from jax_env.config import PATTERNS, TEST_PATTERNS  # noqa: E402
from jax_env.trainer import to_map  # noqa: E402


def parse(setting: str) -> dict:
    backend, _, rest = setting.partition(":")
    if backend not in ("mjx", "native"):
        raise SystemExit(f"setting {setting!r}: the backend must be mjx or native")
    env = {}
    for kv in filter(None, rest.split(",")):
        k, eq, v = kv.partition("=")
        if not eq:
            raise SystemExit(f"setting {setting!r}: {kv!r} is not KEY=VALUE")
        env[k] = json.loads(v)
    return {"backend": backend, "env": env}


def oracle_check(names: list[str], setting: str) -> dict:
    import jax
    import jax.numpy as jnp

    from jax_env import movers, oracle
    from jax_env.config import EnvConfig
    from jax_env.env import Env

    cfg = parse(setting)
    env = Env(EnvConfig.from_dict(cfg["env"]), backend=cfg["backend"])
    motions = [("still", "line", 0.0), ("line", "line", 0.2), ("circle", "circle", 0.4)]
    rows = [(objects.NAMES.index(o), m) for m in motions for o in names for _ in range(3)]
    obj = jnp.asarray([o for o, _ in rows], jnp.int32)
    pat = jnp.asarray([movers.PATTERN_ID[m[1]] for _, m in rows], jnp.int32)
    r = jnp.asarray([m[2] for _, m in rows], jnp.float32)
    t0 = time.perf_counter()
    res = oracle.run_episodes(env, jax.random.key(0), env.cells(len(rows), obj=obj, pattern=pat, ratio=(r, r)))
    out = {"setting": setting, "objects": names, "oracle": True}
    for name, *_ in motions:
        idx = [i for i, (_, m) in enumerate(rows) if m[0] == name]
        out[name] = f"{sum(bool(res['success'][i]) for i in idx)}/{len(idx)}"
        out[name + "_fell"] = sum(bool(res["fell"][i]) for i in idx)
        out[name + "_missed"] = [objects.NAMES[rows[i][0]] for i in idx if not bool(res["success"][i])]
    out["seconds"] = round(time.perf_counter() - t0, 1)
    return out


def main() -> None:
    if len(sys.argv) < 4:
        raise SystemExit(__doc__)
    policy, names, settings = sys.argv[1], sys.argv[2].split(","), sys.argv[3:]
    if names == ["all"]:
        names = list(objects.NAMES)
    if policy == "oracle":
        for setting in settings:
            print(json.dumps(oracle_check(names, setting)), flush=True)
        return
    meta = safe_open(policy, "np").metadata()
    tensors = to_map(load_file(policy))
    slots = [(objects.NAMES.index(o), PATTERNS.index(p), hi - 0.1, hi)
             for o in names for p in TEST_PATTERNS for hi in (0.1, 0.3, 0.5) for _ in range(16)]
    obj, pat, lo, hi = (list(x) for x in zip(*slots))
    for setting in settings:
        b = Backend(json.dumps(parse(setting)))
        t0 = time.perf_counter()
        r = json.loads(b.evaluate_policy(meta["learner"], tensors, 0, obj, pat, lo, hi, meta["env"]))
        n = len(r["success"])
        per = {o: sum(s for s, k in zip(r["success"], obj) if k == objects.NAMES.index(o)) / (n // len(names))
               for o in names}
        print(json.dumps({"setting": setting, "objects": names, "episodes": n, "success": sum(r["success"]) / n,
                          "fell": sum(r["fell"]), "collided": sum(r["collided"]), "mean_length": sum(r["length"]) / n,
                          "success_per_object": per, "seconds": round(time.perf_counter() - t0, 1)}), flush=True)


if __name__ == "__main__":
    main()
