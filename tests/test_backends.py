"""MJX and native MuJoCo agree on a short rollout (the game logic is shared; only physics differs).

Measured differences over these 12 control steps: plate and object 1e-4 m, arm joints 4-11 mrad
(float32 MJX against float64 MuJoCo, through stiff position servos), so the tolerances below
leave a small margin over what the two engines actually do.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jax_env import movers, objects
from jax_env.config import EnvConfig
from jax_env.env import Env
from jax_env.scene import Layout


@pytest.fixture(scope="module")
def mjx_env() -> Env:
    return Env(EnvConfig(), backend="mjx")


def test_backends_agree_on_a_short_rollout(mjx_env, native_env):
    n = 3
    ids = jnp.asarray([objects.NAMES.index(o) for o in ("sugar_box", "tomato_soup_can", "power_drill")], jnp.int32)
    pats = jnp.asarray([movers.PATTERN_ID[p] for p in ("line", "circle", "oval")], jnp.int32)
    outs = {}
    for name, env in (("mjx", mjx_env), ("native", native_env)):
        cells = env.cells(n, ratio=(0.3, 0.5)).replace(obj=ids, pattern=pats)
        s = env.reset(jax.random.key(4), cells=cells)
        traj = []
        for i in range(12):
            a = jnp.tile(jnp.array([[0.3, -0.5, -0.4, 0.5, 1.0]]), (n, 1))
            s = env.step(s, a)
            traj.append((np.asarray(s.game.qpos), np.asarray(s.game.obs_robot), np.asarray(s.game.reward_robot),
                         np.asarray(s.game.reward_mover), np.asarray(s.game.done)))
        outs[name] = traj
    for t, (a, b) in enumerate(zip(outs["mjx"], outs["native"])):
        qa, qb = a[0], b[0]
        np.testing.assert_allclose(qa[:, Layout.arm_q], qb[:, Layout.arm_q], atol=1.5e-2, err_msg=f"arm, step {t}")
        np.testing.assert_allclose(qa[:, Layout.plate_q], qb[:, Layout.plate_q], atol=2e-3, err_msg=f"plate, step {t}")
        np.testing.assert_allclose(qa[:, Layout.obj_pos], qb[:, Layout.obj_pos], atol=5e-3, err_msg=f"object, step {t}")
        np.testing.assert_allclose(a[1], b[1], atol=2e-2, err_msg=f"robot obs, step {t}")
        np.testing.assert_allclose(a[2], b[2], atol=1e-2, err_msg=f"robot reward, step {t}")
        np.testing.assert_allclose(a[3], b[3], atol=1e-2, err_msg=f"mover reward, step {t}")
        np.testing.assert_array_equal(a[4], b[4])
