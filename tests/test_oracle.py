"""The task is feasible in the simulator: a scripted ground-truth grasp picks up every object."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from jax_env import movers, objects, oracle


def _cells(env, ratio: float, pattern: str = "line", reps: int = 1):
    ids = np.tile(np.arange(len(objects.OBJECTS)), reps)
    n = len(ids)
    return env.cells(n).replace(obj=jnp.asarray(ids, jnp.int32),
                                pattern=jnp.full(n, movers.PATTERN_ID[pattern], jnp.int32),
                                ratio_lo=jnp.full(n, ratio), ratio_hi=jnp.full(n, ratio))


def test_oracle_grasps_every_object_from_a_still_plate(native_env):
    res = oracle.run_episodes(native_env, jax.random.key(0), _cells(native_env, 0.0, reps=2))
    failed = [objects.NAMES[o] for o, s in zip(res["obj"], res["success"]) if not s]
    assert not failed, f"oracle failed on {failed}"
    assert np.all(res["length"] < 150)


def test_oracle_grasps_every_object_from_a_slow_line(native_env):
    res = oracle.run_episodes(native_env, jax.random.key(1), _cells(native_env, 0.2, reps=2))
    failed = [objects.NAMES[o] for o, s in zip(res["obj"], res["success"]) if not s]
    assert not failed, f"oracle failed on {failed}"
    assert not res["fell"].any()
