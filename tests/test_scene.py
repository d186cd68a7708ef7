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


@pytest.mark.parametrize("offset", [0.0, 0.0105, 0.013])
def test_mjx_keeps_a_finger_pads_contact_with_the_can_off_its_centre(offset):
    """A finger pad (the scene's pad box) pressed 1.5 mm into the can's side, its centre `offset`
    beside the can's axis: beyond 9.5 mm the axis lies past the pad's face, where MJX's
    capsule-box collider found no contact (native MuJoCo did) and learned grasps closed the
    fingers through the can (docs/results/cpu_s32/README.md). The pads meet the can's spheres
    instead, which both engines collide alike."""
    from mujoco import mjx

    can = objects.OBJECTS[objects.NAMES.index("tomato_soup_can")]
    r = can.half[0]
    px, py, pz = scene.load_model().geom("lf_pad").size
    side = "".join(f'<geom type="sphere" size="{s.size[0]}" pos="{s.pos[0]} {s.pos[1]} {s.pos[2]}"/>'
                   for s in objects.pad_spheres(can.capsule))
    xml = f"""<mujoco><option gravity="0 0 0"/><worldbody>
      <body name="can"><freejoint/>{side}</body>
      <body name="pad" pos="{offset} {r + py - 0.0015} {can.grasp_pos[2]}">
        <joint type="slide" axis="0 1 0"/><geom type="box" size="{px} {py} {pz}"/></body>
    </worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    native = sorted(float(c.dist) for c in d.contact[:d.ncon])
    mx = mjx.put_model(m)
    dist = np.asarray(mjx.forward(mx, mjx.make_data(mx))._impl.contact.dist)
    assert native and all(x < -0.001 for x in native)
    np.testing.assert_allclose(sorted(x for x in dist if x < 0), native, atol=1e-5)


def test_collision_masks_and_solver():
    from jax_env.config import EnvConfig
    m = scene.load_model()
    # the MJCF states the config's default solver, so a tool that loads the scene alone (a viewer,
    # `mujoco.rollout` of the bare model) steps the same physics as the environment
    assert (m.opt.iterations, m.opt.ls_iterations) == (EnvConfig().solver_iterations, EnvConfig().ls_iterations)
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP
    for g in range(m.ngeom):
        gt = m.geom_type[g]
        assert gt != mujoco.mjtGeom.mjGEOM_CYLINDER, "MJX has no cylinder-box collisions"
        assert gt != mujoco.mjtGeom.mjGEOM_MESH or m.geom_contype[g] == 0
    # robot geoms (links and hand 4, pads 8) never collide with each other
    robot = [g for g in range(m.ngeom) if m.geom_contype[g] in (4, 8)]
    assert len(robot) == 6 and all(m.geom_conaffinity[g] & 12 == 0 for g in robot)
    # of a can's side the pads meet only the spheres, the rest only the capsule
    pads = [m.geom(n).id for n in ("lf_pad", "rf_pad")]
    def meet(a, b):
        return bool(m.geom_contype[a] & m.geom_conaffinity[b] or m.geom_contype[b] & m.geom_conaffinity[a])
    spheres = [m.geom(f"obj_sphere{i}").id for i in range(3)]
    cap = m.geom("obj_cap").id
    assert all(meet(p, s) for p in pads for s in spheres) and not any(meet(p, cap) for p in pads)
    others = [g for g in range(m.ngeom) if m.geom_contype[g] & 6 and g not in pads]
    assert others and not any(meet(o, s) for o in others for s in spheres) and all(
        meet(o, cap) for o in others if m.geom_contype[o] == 4)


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
    # the settings are this Env's: the cached scene model keeps the MJCF's
    fresh, cached = mujoco.MjModel.from_xml_path(str(scene.SCENE_XML)), scene.load_model()
    assert (cached.opt.timestep, cached.opt.iterations, cached.opt.ls_iterations) == (
        fresh.opt.timestep, fresh.opt.iterations, fresh.opt.ls_iterations) != (0.01, 4, 7)
    with pytest.raises(ValueError, match="solver_iterations"):
        EnvConfig.from_dict({"solver_iterations": 0})


def test_the_contact_cap_sizes_the_mjx_problem():
    """`env.max_contacts` caps the contacts per friction dimension that MJX's solver sees (the
    nearest first); 0 keeps every candidate slot."""
    from mujoco import mjx

    from jax_env.config import EnvConfig
    from jax_env.env import Env
    sizes = {}
    for cap in (6, 16, 0):
        impl = Env(EnvConfig(max_contacts=cap), backend="mjx").backend.data0._impl
        sizes[cap] = (impl.contact.dist.shape[0], impl.efc_J.shape[0])
        # a cap is its Env's alone: the cached scene model (and so the next Env) keeps every slot
        assert mjx.make_data(mjx.put_model(scene.load_model()))._impl.contact.dist.shape[0] == 79
    limits = 11  # joint-limit rows
    assert sizes[0] == (79, 35 + 44 * 4 + limits)  # 35 frictionless (condim 1), 44 with friction
    assert sizes[16] == (32, 16 + 16 * 4 + limits)
    assert sizes[6] == (12, 6 + 6 * 4 + limits)
    assert EnvConfig().max_contacts == 6  # the default: 41 rows
    with pytest.raises(ValueError, match="max_contacts"):
        EnvConfig.from_dict({"max_contacts": -1})


def test_the_profiles_physics_variants_each_switch_one_part_off():
    """`python -m jax_env.profile`'s variants: what each removes from the MJX problem (the
    constraint rows, the contacts, the solver iterations), the rest of the model unchanged."""
    from mujoco import mjx

    from jax_env.profile import VARIANTS, physics_variant
    mx = mjx.put_model(scene.load_model())
    rows = {}
    for name in VARIANTS:
        v = physics_variant(mx, name)
        d = mjx.make_data(v)._impl
        rows[name] = (d.contact.dist.shape[0], d.efc_J.shape[0], v.opt.iterations, v.opt.ls_iterations)
        assert v.body_mass.shape == mx.body_mass.shape and v.opt.timestep == mx.opt.timestep
    full = rows["default"]
    assert full[:2] == (79, 222) and full[2:] == (mx.opt.iterations, mx.opt.ls_iterations)
    assert rows["no_constraint"][1] == 0  # collision runs, nothing enters the solver
    assert rows["no_contact"][:2] == (0, 11)  # the joint-limit rows stay
    assert rows["iter1_ls1"] == full[:2] + (1, 1)
    assert rows["one_object"] == full  # the same model; only the profile's batching differs
    with pytest.raises(ValueError, match="unknown physics variant"):
        physics_variant(mx, "no_gravity")
