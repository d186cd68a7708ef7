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


# Arrays that differ between the compiled object models but that MJX's step does not read: the
# native engine's bounding volumes and simple-body flags, lights, and the sparse mass-matrix
# layout (MJX on a GPU or CPU uses a dense mass matrix at this nv)
MJX_UNREAD = {"bvh_aabb", "bvh_nodeid", "geom_aabb", "dof_M0", "dof_length", "light_poscom0", "mapM2D",
              "body_sameframe", "geom_sameframe", "body_simple", "dof_simplenum"}
SPARSE_ONLY = {"M_rowadr", "M_rownnz"}


def test_the_batched_mjx_model_carries_every_per_object_array_mjx_reads(mjx_env):
    """MJX steps one model whose per-object arrays are swapped in per environment; an array that
    MuJoCo's compiler derives per object but the swap left out keeps the template object's value
    (`body_invweight0` did: every object's contacts were regularised as the potted meat can's,
    and on MJX the Rubik's cube fell off the plate in 0.17 of the episodes, against 0.01 natively)."""
    import pathlib

    from mujoco.mjx._src import support

    models = mjx_env.object_models
    m0 = mjx_env.model  # the template MJX was given (put_model)
    arrays = [n for n in dir(m0) if not n.startswith("_") and isinstance(getattr(m0, n), np.ndarray)]
    differ = {n for n in arrays for m in models
              if getattr(m, n).shape == getattr(m0, n).shape and not np.allclose(getattr(m, n), getattr(m0, n))}
    fields = mjx_env.backend.fields
    missing = differ - set(fields) - MJX_UNREAD - SPARSE_ONLY
    assert not missing, f"per-object arrays MJX reads but the batched model does not swap: {sorted(missing)}"
    # the arrays called unread really are unread by this MJX version's step
    src = pathlib.Path(support.__file__).parent
    code = "".join(p.read_text() for p in src.glob("*.py")
                   if not p.name.endswith("_test.py") and p.name not in ("types.py", "io.py"))
    assert [n for n in MJX_UNREAD if f".{n}" in code] == []
    assert not support.is_sparse(mjx_env.model)
    # and the swapped values are each object's compiled ones
    for k, m in enumerate(models):
        for name, v in fields.items():
            np.testing.assert_allclose(np.asarray(v[k]), getattr(m, name), rtol=1e-6, atol=1e-9, err_msg=name)
