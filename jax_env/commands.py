"""The Python side of the `grasparl` commands, called by the Rust CLI (orchestrator/src/cli.rs).

Each function takes plain keyword arguments and returns a JSON string, so the boundary carries
only plain data; Rust owns argument parsing, printing and exit codes.
"""

from __future__ import annotations

import json
import os
import platform
import time

import jax
import jax.numpy as jnp
import numpy as np

from . import movers, oracle
from . import objects as objmod
from .config import EnvConfig, PATTERNS
from .env import Env


def device_name() -> str:
    d = jax.devices()[0]
    if d.platform != "cpu":
        return d.device_kind
    model = platform.processor() or "CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{model} ({len(os.sched_getaffinity(0))} cores)"


def resolve_backend(backend: str) -> str:
    """`auto`: MJX where JAX has an accelerator, native MuJoCo on a CPU-only machine."""
    if backend == "auto":
        return "mjx" if jax.default_backend() != "cpu" else "native"
    if backend not in ("mjx", "native"):
        raise ValueError(f"unknown backend {backend!r}")
    return backend


def env_check(backend: str = "auto", objects: str = "all", patterns: list[str] | None = None,
              speed_ratio: float = 0.2, seed: int = 0) -> str:
    """Oracle grasp of each object from a still plate ('still') and from each scripted pattern."""
    patterns = patterns or ["still", "line"]
    bad = [p for p in patterns if p != "still" and p not in PATTERNS]
    if bad:
        raise ValueError(f"unknown pattern(s) {bad}; choose 'still' or from {', '.join(PATTERNS)}")
    ids = objmod.object_ids(objects)
    env = Env(EnvConfig(), backend=resolve_backend(backend))
    rows_spec = [(o, p) for p in patterns for o in ids]
    n = len(rows_spec)
    obj = jnp.asarray([o for o, _ in rows_spec], jnp.int32)
    pat = jnp.asarray([movers.PATTERN_ID["line" if p == "still" else p] for _, p in rows_spec], jnp.int32)
    r = jnp.asarray([0.0 if p == "still" else speed_ratio for _, p in rows_spec], jnp.float32)
    cells = env.cells(n, obj=obj, pattern=pat, ratio=(r, r))
    res = oracle.run_episodes(env, jax.random.key(seed), cells)
    rows = [{"object": objmod.NAMES[o], "pattern": p, "speed_ratio": 0.0 if p == "still" else speed_ratio,
             "success": bool(res["success"][i]), "steps": int(res["length"][i]), "fell": bool(res["fell"][i])}
            for i, (o, p) in enumerate(rows_spec)]
    return json.dumps(rows)


def _reference_native(env: Env, batch: int, steps: int) -> float:
    """Physics steps/s of bare `mujoco.rollout` on the same model, random controls, one object."""
    import mujoco
    from mujoco import rollout

    nthread = len(os.sched_getaffinity(0))
    m = env.object_models[0]
    datas = [mujoco.MjData(m) for _ in range(nthread)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    d = mujoco.MjData(m)
    mujoco.mj_resetData(m, d)
    d.qpos[:] = np.asarray(env.reset(jax.random.key(0), batch=1).game.qpos[0])
    s0 = np.zeros(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, s0, spec)
    state = np.tile(s0, (batch, 1))
    nstep = steps * env.cfg.substeps
    rng = np.random.default_rng(0)
    ctrl = np.tile(d.ctrl, (batch, nstep, 1)) + rng.normal(0, 0.01, (batch, nstep, m.nu))
    with rollout.Rollout(nthread=nthread) as r:
        r.rollout(m, datas, state, ctrl[:, :10], nstep=10)  # warm-up
        t0 = time.perf_counter()
        r.rollout(m, datas, state, ctrl, nstep=nstep)
        dt = time.perf_counter() - t0
    return batch * nstep / dt


def bench_env(backend: str = "auto", batch: int = 1024, steps: int = 200, reference: bool = False,
              solver: list[int] | None = None, max_contacts: int | None = None) -> str:
    """Full environment control steps/s with scripted movers and uniform random robot actions;
    `solver` = [iterations, ls_iterations] and `max_contacts` override the config's (to compare
    settings in one run)."""
    backend = resolve_backend(backend)
    override = {} if solver is None else {"solver_iterations": solver[0], "ls_iterations": solver[1]}
    if max_contacts is not None:
        override["max_contacts"] = max_contacts
    env = Env(EnvConfig.from_dict(override), backend=backend)  # from_dict validates the override
    key = jax.random.key(0)
    s = env.reset(key, batch=batch)
    t0 = time.perf_counter()
    if backend == "mjx":
        def body(s, k):
            a = jax.random.uniform(k, (batch, 5), minval=-1.0, maxval=1.0)
            return env._step_mjx(s, a, None, scripted=True), ()

        run = jax.jit(lambda s, k: jax.lax.scan(body, s, jax.random.split(k, steps))[0])
        s = jax.block_until_ready(run(s, key))  # compile + warm-up
        compile_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        s = jax.block_until_ready(run(s, jax.random.key(1)))
        seconds = time.perf_counter() - t0
    else:
        acts = jax.random.uniform(key, (steps + 5, batch, 5), minval=-1.0, maxval=1.0)
        for i in range(5):  # compile the jitted game halves
            s = env.step(s, acts[i])
        jax.block_until_ready(s.game.qpos)
        compile_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        for i in range(5, steps + 5):
            s = env.step(s, acts[i])
        jax.block_until_ready(s.game.qpos)
        seconds = time.perf_counter() - t0
    ctrl_sps = batch * steps / seconds
    out = {"backend": backend, "device": device_name(), "batch": batch, "steps": steps,
           "substeps": env.cfg.substeps, "seconds": seconds, "control_steps_per_s": ctrl_sps,
           "physics_steps_per_s": ctrl_sps * env.cfg.substeps, "compile_s": compile_s,
           "solver": [env.cfg.solver_iterations, env.cfg.ls_iterations], "max_contacts": env.cfg.max_contacts}
    if reference:
        ref = _reference_native(env, batch, min(steps, 100))
        out["reference_physics_steps_per_s"] = ref
        out["ratio_to_reference"] = out["physics_steps_per_s"] / ref
    return json.dumps(out)


def figure_patterns(out: str = "docs/patterns.png", episodes: int = 6, seed: int = 0) -> str:
    from .figures import patterns_figure

    path = patterns_figure(out, episodes=episodes, seed=seed)
    return json.dumps({"out": str(path)})


def figure_curves(runs: list[list[str]], out: str = "docs/learning_curve.png", metric: str = "test") -> str:
    from .figures import curves_figure

    path = curves_figure([(label, run) for label, run in runs], out, metric=metric)
    return json.dumps({"out": str(path)})


def train_predictor(out: str = "baselines/models", steps: int = 3000, seed: int = 0) -> str:
    from . import predictor

    return json.dumps(predictor.train(out, steps=steps, seed=seed))
