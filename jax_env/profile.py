"""Times the parts of one MJX environment step separately (where does the step's time go?).

    python -m jax_env.profile --batch 4096 [--parts bare,env,settle] [--settle 20]

Prints one JSON object: seconds per control step of bare physics (10 MJX steps), physics
without sensors, with fewer solver iterations, the environment's own physics step (with the
per-environment object), and the game logic before (controls, IK, movers) and after
(observations, rewards, auto-reset) physics; and the physics step again after `--settle`
random steps, when contacts are active.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any, Callable

import jax
import jax.numpy as jnp
import mujoco

from . import scene
from .config import EnvConfig
from .env import Env


PARTS = ("bare", "env", "settle")


def _time(f: Callable[[Any], Any], x: Any, reps: int = 3) -> dict[str, float]:
    t = time.perf_counter()
    jax.block_until_ready(f(x))
    compile_s = time.perf_counter() - t
    t = time.perf_counter()
    for _ in range(reps):
        jax.block_until_ready(f(x))
    return {"compile_s": compile_s, "seconds": (time.perf_counter() - t) / reps}


def _physics(m: mujoco.MjModel, batch: int, substeps: int):
    """Bare MJX steps of one model (no per-environment object), for comparison."""
    from mujoco import mjx

    mx = mjx.put_model(m)
    d = jax.vmap(lambda _: mjx.make_data(mx))(jnp.arange(batch))

    def run(d):
        return jax.lax.scan(lambda d, _: (jax.vmap(lambda x: mjx.step(mx, x))(d), ()), d, None, length=substeps)[0]

    return jax.jit(run), d


def profile(batch: int, settle: int = 0, parts: tuple[str, ...] = PARTS) -> dict[str, dict[str, float]]:
    """Times the requested parts (`bare`: MJX steps of the plain scene and two variants; `env`:
    the environment's own pieces; `settle`: its physics step after `settle` random steps). Each
    result is also printed to stderr as it comes, so a run cut short still reports."""
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        raise ValueError(f"unknown part(s) {', '.join(unknown)}; choose from {', '.join(PARTS)}")
    cfg = EnvConfig()
    out: dict[str, dict[str, float]] = {}

    def record(name: str, r: dict[str, float]) -> None:
        out[name] = r
        print(json.dumps({name: r}), file=sys.stderr, flush=True)

    if "bare" in parts:
        m = scene.load_model()
        f, d = _physics(m, batch, cfg.substeps)
        record("physics", _time(f, d))
        spec = mujoco.MjSpec.from_file(str(scene.SCENE_XML))
        for sn in list(spec.sensors):
            spec.delete(sn)
        f, d = _physics(spec.compile(), batch, cfg.substeps)
        record("physics_no_sensors", _time(f, d))
        spec = mujoco.MjSpec.from_file(str(scene.SCENE_XML))
        spec.option.iterations, spec.option.ls_iterations = 2, 4
        f, d = _physics(spec.compile(), batch, cfg.substeps)
        record("physics_iter2_ls4", _time(f, d))
    if not ({"env", "settle"} & set(parts)):
        return out
    env = Env(cfg, backend="mjx")
    s = env.reset(jax.random.key(0), batch=batch)
    a = jnp.zeros((batch, 5))
    pre = jax.jit(lambda g: env._pre(g, a, None, scripted=True))
    gm, ctrl = pre(s.game)
    # the environment's own physics step: per-environment object, sensors over the substeps
    step = jax.jit(jax.vmap(env.backend.step_one))
    if "env" in parts:
        record("game_pre", _time(pre, s.game))
        record("physics_env_backend", _time(lambda p: step(p, ctrl, gm.obj_id), s.phys))
        res = step(s.phys, ctrl, gm.obj_id)
        post = jax.jit(env._post)
        record("game_post", _time(lambda g: post(g, *res[1:]), gm))
    if settle and "settle" in parts:
        # the same physics step once objects rest on the plate and the robot moves: contacts
        # are active and the constraint solver runs its iterations
        def body(s, k):
            return env._step_mjx(s, jax.random.uniform(k, (batch, 5), minval=-1, maxval=1), None, scripted=True), ()

        s = jax.jit(lambda s: jax.lax.scan(body, s, jax.random.split(jax.random.key(1), settle))[0])(s)
        gm, ctrl = pre(s.game)
        record("physics_env_backend_settled", _time(lambda p: step(p, ctrl, gm.obj_id), s.phys))
    return out


def main() -> None:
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
