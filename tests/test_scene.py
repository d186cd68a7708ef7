"""The physics scene: kinematics against MuJoCo, object dimensions, masks and solver options."""

from __future__ import annotations

import json
import pathlib

import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from jax_env import game, objects, scene

FIXTURE = pathlib.Path(__file__).parent / "fixtures" / "panda_fk.json"


def _random_q(rng: np.random.Generator, ch: scene.Chain) -> np.ndarray:
    return rng.uniform(ch.q_low, ch.q_high)


def test_jax_fk_matches_mujoco_site():
    m = scene.load_model()
    d = mujoco.MjData(m)
    ch = scene.chain(m)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = _random_q(rng, ch)
        d.qpos[scene.Layout.arm_q] = q
        mujoco.mj_kinematics(m, d)
        p, R, _ = game.fk_jac(ch, jnp.asarray(q))
        np.testing.assert_allclose(np.asarray(p), d.site("tcp").xpos, atol=2e-5)
        np.testing.assert_allclose(np.asarray(R), d.site("tcp").xmat.reshape(3, 3), atol=2e-5)


def test_jax_jacobian_matches_mujoco():
    m = scene.load_model()
    d = mujoco.MjData(m)
    ch = scene.chain(m)
    q = _random_q(np.random.default_rng(1), ch)
    d.qpos[scene.Layout.arm_q] = q
    mujoco.mj_forward(m, d)
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jp, jr, m.site("tcp").id)
    _, _, J = game.fk_jac(ch, jnp.asarray(q))
    np.testing.assert_allclose(np.asarray(J), np.vstack([jp[:, :7], jr[:, :7]]), atol=1e-4)


def test_rust_fk_fixture_is_current():
    """tests/fixtures/panda_fk.json (used by the Rust kinematics tests) agrees with MuJoCo."""
    m = scene.load_model()
    d = mujoco.MjData(m)
    ch = scene.chain(m)
    cases = json.loads(FIXTURE.read_text())
    assert len(cases) >= 10
    for c in cases:
        mujoco.mj_resetData(m, d)
        d.qpos[scene.Layout.arm_q] = c["q"]
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(d.site("tcp").xpos, c["pos"], atol=1e-7)
        np.testing.assert_allclose(d.site("tcp").xmat.reshape(3, 3), c["rot"], atol=1e-7)
        mujoco.mj_forward(m, d)
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, m.site("tcp").id)
        np.testing.assert_allclose(np.vstack([jp[:, :7], jr[:, :7]]), c["jac"], atol=1e-7)
    assert np.all(np.array([c["q"] for c in cases]) >= ch.q_low - 1e-9)


def test_objects_match_spec_dimensions():
    spec = {  # name: (mass kg, OBB full extents m), SPEC §4 / YCB
        "potted_meat_can": 0.370, "rubiks_cube": 0.252, "tomato_soup_can": 0.349,
        "sugar_box": 0.514, "mustard_bottle": 0.603, "power_drill": 0.895,
    }
    models = objects.compile_object_models(scene.SCENE_XML)
    for k, obj in enumerate(objects.OBJECTS):
        m = models[k]
        assert m.body("object").mass[0] == pytest.approx(obj.mass)
        assert obj.mass == pytest.approx(spec[obj.name], rel=0.05)
        assert obj.grasp_width < 0.08, "fits the Panda's 8 cm jaw"
        assert np.all(np.asarray(obj.half) > 0.01)


def test_collision_masks_and_solver():
    m = scene.load_model()
    assert m.opt.iterations <= 10 and m.opt.ls_iterations <= 10
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP
    for g in range(m.ngeom):
        gt = m.geom_type[g]
        assert gt != mujoco.mjtGeom.mjGEOM_CYLINDER, "MJX has no cylinder-box collisions"
        assert gt != mujoco.mjtGeom.mjGEOM_MESH or m.geom_contype[g] == 0
    # robot geoms never collide with each other (contype 4 vs conaffinity 1)
    robot = [g for g in range(m.ngeom) if m.geom_contype[g] == 4]
    assert robot and all(m.geom_conaffinity[g] & 4 == 0 for g in robot)


def test_rust_fk_fixture_matches_mjx_kinematics():
    """The Rust kinematics (tested against this fixture) agree with MJX's own positions."""
    import jax
    from mujoco import mjx

    m = scene.load_model()
    mx = mjx.put_model(m)
    cases = json.loads(FIXTURE.read_text())
    tcp = m.site("tcp").id

    @jax.jit
    def site(q):
        d = mjx.make_data(mx).replace(qpos=jnp.zeros(m.nq).at[scene.Layout.arm_q].set(q))
        d = mjx.kinematics(mx, d)
        return d.site_xpos[tcp], d.site_xmat[tcp]

    for c in cases[:6]:
        p, R = site(jnp.asarray(c["q"], jnp.float32))
        np.testing.assert_allclose(np.asarray(p), c["pos"], atol=2e-5)
        np.testing.assert_allclose(np.asarray(R).reshape(3, 3), c["rot"], atol=2e-5)


def test_the_physics_timestep_follows_the_config():
    """control_dt / substeps is the physics step of every model the backends use (the MJCF's
    0.005 s is only the default's value)."""
    from jax_env.config import EnvConfig
    from jax_env.env import Env
    env = Env(EnvConfig(control_dt=0.05, substeps=5, solver_iterations=4, ls_iterations=7), backend="native")
    models = [env.model, *env.object_models]
    assert [m.opt.timestep for m in models] == [0.01] * (1 + len(objects.OBJECTS))
    assert env.backend.models[0].opt.timestep == 0.01
    assert {(m.opt.iterations, m.opt.ls_iterations) for m in models} == {(4, 7)}
    with pytest.raises(ValueError, match="solver_iterations"):
        EnvConfig.from_dict({"solver_iterations": 0})
