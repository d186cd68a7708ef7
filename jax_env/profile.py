"""Times the parts of one MJX environment step separately (where does the step's time go?).

    python -m jax_env.profile --batch 4096 [--parts variants,env,settle] [--settle 20]

Prints one JSON object, seconds per control step (10 MJX steps) of:
- `variants`: the environment's own physics step (its solver, timestep and contact cap, the
  per-environment object) as it is and with one part switched off (the constraint solver;
  contacts, i.e. collision and contact rows; all but one solver and line-search iteration), so
  that the differences split the step into kinematics and dynamics, collision and solver; from
  the state after `--settle` random steps (the reset state with `--settle 0`, where the objects
  have not yet touched the plate);
- `env`: that step from the reset state, and the game logic before (controls, IK, movers) and
  after (observations, rewards, auto-reset) physics;
- `settle`: the step again after `--settle` random steps, when contacts are active.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import json
import sys
import time
from typing import Any, Callable

import jax
import jax.numpy as jnp

from .config import EnvConfig
from .env import Env


PARTS = ("variants", "env", "settle")


def _time(f: Callable[[Any], Any], x: Any, reps: int = 3) -> dict[str, float]:
    t = time.perf_counter()
    jax.block_until_ready(f(x))
    compile_s = time.perf_counter() - t
    t = time.perf_counter()
    for _ in range(reps):
        jax.block_until_ready(f(x))
    return {"compile_s": compile_s, "seconds": (time.perf_counter() - t) / reps}


# each variant switches one part of the physics off; `iter1_ls1` keeps the solver's set-up (the
# constraint rows, the first Newton step) and drops the iterations after it; `one_object` gives
# every environment the same object (no per-environment model fields: the cost of MJX model
# batching)
VARIANTS = ("default", "no_constraint", "no_contact", "iter1_ls1", "one_object")


def physics_variant(mx: Any, name: str) -> Any:
    """The MJX model `mx` with one part of the physics switched off (see VARIANTS)."""
    from mujoco.mjx._src.types import DisableBit

    o = mx.opt
    if name in ("default", "one_object"):
        return mx
    if name == "no_constraint":
        return mx.replace(opt=o.replace(disableflags=o.disableflags | DisableBit.CONSTRAINT))
    if name == "no_contact":
        return mx.replace(opt=o.replace(disableflags=o.disableflags | DisableBit.CONTACT))
    if name == "iter1_ls1":
        return mx.replace(opt=o.replace(iterations=1, ls_iterations=1))
    raise ValueError(f"unknown physics variant {name!r}; choose from {', '.join(VARIANTS)}")


def _physics(env: Env, mx: Any, phys: Any, one_object: bool = False):
    """The environment's own physics step (per-environment object, sensors over the substeps)
    with the MJX model `mx` (a variant of the environment's), and the states `phys` moved into
    data of `mx`'s sizes (a variant without constraints has no constraint rows). With
    `one_object` the object id is one number for the whole batch, so the model is not batched."""
    from mujoco import mjx

    backend = copy.copy(env.backend)
    backend.model = mx
    d0 = mjx.make_data(mx)
    d = jax.vmap(lambda q, v: d0.replace(qpos=q, qvel=v))(phys.qpos, phys.qvel)
    return jax.jit(jax.vmap(backend.step_one, in_axes=(0, 0, None if one_object else 0))), d


def profile(batch: int, settle: int = 0, parts: tuple[str, ...] = PARTS) -> dict[str, dict[str, float]]:
    """Times the requested parts (`variants`: the environment's physics step and its variants;
    `env`: the environment's own pieces; `settle`: its physics step after `settle` random steps).
    Each result is also printed to stderr as it comes, so a run cut short still reports."""
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        raise ValueError(f"unknown part(s) {', '.join(unknown)}; choose from {', '.join(PARTS)}")
    cfg = EnvConfig()
    out: dict[str, dict[str, float]] = {}

    def record(name: str, r: dict[str, float]) -> None:
        out[name] = r
        print(json.dumps({name: r}), file=sys.stderr, flush=True)

    env = Env(cfg, backend="mjx")
    s = env.reset(jax.random.key(0), batch=batch)
    a = jnp.zeros((batch, 5))
    pre = jax.jit(lambda g: env._pre(g, a, None, scripted=True))
    step = jax.jit(jax.vmap(env.backend.step_one))
    settled = None
    if settle and ({"variants", "settle"} & set(parts)):
        # objects resting on the plate and a moving robot: contacts are active and the
        # constraint solver has work in every environment
        def body(s, k):
            return env._step_mjx(s, jax.random.uniform(k, (batch, 5), minval=-1, maxval=1), None, scripted=True), ()

        settled = jax.jit(lambda s: jax.lax.scan(body, s, jax.random.split(jax.random.key(1), settle))[0])(s)
    if "variants" in parts:
        src = settled if settled is not None else s
        g, c = pre(src.game)
        for name in VARIANTS:
            one = name == "one_object"
            f, d = _physics(env, physics_variant(env.backend.model, name), src.phys, one)
            ids = g.obj_id[0] if one else g.obj_id
            record(f"physics_{name}", _time(lambda p: f(p, c, ids), d))
    gm, ctrl = pre(s.game)
    # the environment's own physics step: per-environment object, sensors over the substeps
    if "env" in parts:
        record("game_pre", _time(pre, s.game))
        record("physics_env_backend", _time(lambda p: step(p, ctrl, gm.obj_id), s.phys))
        res = step(s.phys, ctrl, gm.obj_id)
        post = jax.jit(env._post)
        record("game_post", _time(lambda g: post(g, *res[1:]), gm))
    if settled is not None and "settle" in parts:
        gm, ctrl = pre(settled.game)
        record("physics_env_backend_settled", _time(lambda p: step(p, ctrl, gm.obj_id), settled.phys))
    return out


def main() -> None:
    # MJX prints the failed import of its optional Warp backend to stdout, ahead of the JSON
    with contextlib.redirect_stdout(sys.stderr):
        import mujoco.mjx  # noqa: F401
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=4096)
    ap.add_argument("--settle", type=int, default=20, help="random steps before the settled physics timing (0: skip)")
    ap.add_argument("--parts", default=",".join(PARTS), help=f"comma list of {', '.join(PARTS)}")
    a = ap.parse_args()
    parts = tuple(p.strip() for p in a.parts.split(",") if p.strip())
    print(json.dumps({"device": jax.devices()[0].device_kind, "batch": a.batch,
                      "parts": profile(a.batch, a.settle, parts)}, indent=1))


if __name__ == "__main__":
    main()
