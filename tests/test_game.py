"""Game rules: rewards on constructed states, ramming pushes the object off, determinism."""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jax_env import game, movers, objects
from jax_env.config import EnvConfig
from jax_env.scene import Layout, quat_to_mat


def _geo(tcp, opos, half=(0.05, 0.05, 0.05)):
    tcp, opos, half = (jnp.asarray(v, jnp.float32) for v in (tcp, opos, half))
    R = jnp.eye(3)
    return dict(tcp=tcp, opos=opos, R_o=R, half=half, kp=game.keypoints(opos, R, half))


NO_CONTACT = jnp.zeros(9, bool)
PADS = NO_CONTACT.at[0].set(True).at[1].set(True)
TOP = Layout.plate_top


def test_ogar_reward_far_from_object():
    cfg = EnvConfig()
    r = game.rewards(cfg, _geo([0.4, 0.0, 0.4], [0.4, 0.1, 0.07]), 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    # d12 to the top centre (0.4, 0.1, 0.12): sqrt(0.1^2 + 0.28^2)
    d = np.hypot(0.1, 0.28)
    assert float(r["d12"]) == pytest.approx(d, abs=1e-6)
    assert float(r["r1"]) == pytest.approx(-d + cfg.p_time, abs=1e-6)
    assert float(r["r2"]) == pytest.approx(d, abs=1e-6)  # far: no P_close
    assert not bool(r["success"]) and not bool(r["fell"])


def test_ogar_reward_inside_box_and_close_mover_penalty():
    cfg = EnvConfig()
    r = game.rewards(cfg, _geo([0.41, 0.0, 0.09], [0.4, 0.0, 0.07]), 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    assert bool(r["in_box"])
    assert float(r["r1"]) == pytest.approx(cfg.r_box + cfg.p_time, abs=1e-6)
    d = float(np.sqrt(0.01 ** 2 + 0.03 ** 2))
    assert float(r["r2"]) == pytest.approx(d - cfg.d_safe, abs=1e-6)


def test_r_box_mode_withholds_r_b_from_a_gripper_closed_on_nothing():
    spec, fix = EnvConfig(), EnvConfig.from_dict({"r_box_mode": "open_or_holding"})
    geo = _geo([0.41, 0.0, 0.09], [0.4, 0.0, 0.07])
    late = spec.grasp_settle_steps + 1
    r_b = spec.r_box + spec.p_time
    for cfg in (spec, fix):  # open, in the closing window, or holding the object: R_b either way
        for closed_for, pads in ((0, NO_CONTACT), (1, NO_CONTACT), (spec.grasp_settle_steps, NO_CONTACT), (late, PADS)):
            r = game.rewards(cfg, geo, 0.07, closed_for, pads, pads, TOP)
            assert float(r["r1"]) == pytest.approx(r_b, abs=1e-6), (cfg.r_box_mode, closed_for)
    # closed past the window with neither pad on the object: the spec's rule still pays R_b, the
    # fix pays the distance term instead (d12 to the top centre (0.4, 0, 0.12))
    r = game.rewards(spec, geo, 0.07, late, NO_CONTACT, NO_CONTACT, TOP)
    assert float(r["r1"]) == pytest.approx(r_b, abs=1e-6)
    r = game.rewards(fix, geo, 0.07, late, NO_CONTACT, NO_CONTACT, TOP)
    assert bool(r["in_box"])
    assert float(r["r1"]) == pytest.approx(-np.hypot(0.01, 0.03) + fix.p_time, abs=1e-6)
    with pytest.raises(ValueError, match="r_box_mode"):
        EnvConfig.from_dict({"r_box_mode": "sometimes"})


def test_r_box_region_parts_pays_r_b_inside_the_drills_l_not_in_its_empty_box():
    drill = objects.OBJECTS[objects.NAMES.index("power_drill")]
    pos, half = objects.reward_parts(drill)
    opos = jnp.asarray([0.4, 0.0, 0.07])

    def geo(local):
        g = _geo(opos + jnp.asarray(local), opos, drill.half)
        return {**g, "part_pos": jnp.asarray(pos, jnp.float32), "part_half": jnp.asarray(half, jnp.float32)}

    obb, parts = EnvConfig(), EnvConfig.from_dict({"r_box_region": "parts"})
    r_b = obb.r_box + obb.p_time
    empty = geo([-0.06, 0.0, 0.02])   # in the OBB, beside the handle and below the barrel's end: air
    handle = geo([0.02, 0.0, 0.0075])  # the oracle's grasp point, inside the handle
    for g in (empty, handle):
        assert float(game.rewards(obb, g, 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)["r1"]) == pytest.approx(r_b, abs=1e-6)
    r = game.rewards(parts, handle, 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    assert bool(r["in_box"]) and float(r["r1"]) == pytest.approx(r_b, abs=1e-6)
    r = game.rewards(parts, empty, 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    assert not bool(r["in_box"]) and float(r["r1"]) == pytest.approx(-float(r["d12"]) + parts.p_time, abs=1e-6)
    # a single-box object's parts are its OBB; a can's region is its OBB
    for o in objects.OBJECTS:
        pos, half = objects.reward_parts(o)
        if len(o.boxes) == 1:
            np.testing.assert_allclose(pos[0], 0.0, atol=1e-9)
            np.testing.assert_allclose(half[0], o.half, atol=1e-9)
            assert np.all(half[1:] < 0)
    with pytest.raises(ValueError, match="r_box_region"):
        EnvConfig.from_dict({"r_box_region": "hull"})


def test_collision_penalty_and_its_ablation():
    cfg = EnvConfig()
    touch = NO_CONTACT.at[4].set(True)  # the hand touches the object
    geo = _geo([0.4, 0.2, 0.2], [0.4, 0.0, 0.07])
    r = game.rewards(cfg, geo, 0.07, 0, touch, touch, TOP)
    base = -float(r["d12"]) + cfg.p_time
    assert bool(r["collided"])
    assert float(r["r1"]) == pytest.approx(base + cfg.p_coll, abs=1e-6)
    r = game.rewards(dataclasses.replace(cfg, collision_check=False), geo, 0.07, 0, touch, touch, TOP)
    assert float(r["r1"]) == pytest.approx(base, abs=1e-6)
    # pads touching a closed gripper is a grasp, not a collision
    r = game.rewards(cfg, geo, 0.07, 1, PADS, PADS, TOP)
    assert not bool(r["collided"])


def test_one_pad_on_a_closing_gripper_is_a_grasp_under_way_not_a_collision():
    cfg = EnvConfig()
    geo = _geo([0.4, 0.02, 0.09], [0.4, 0.0, 0.07])
    one_pad = NO_CONTACT.at[0].set(True)
    closing = game.rewards(cfg, geo, 0.07, 1, one_pad, one_pad, TOP)
    assert not bool(closing["collided"])
    # the same touch with the gripper open is a collision, and so is the hand with it closed
    assert bool(game.rewards(cfg, geo, 0.07, 0, one_pad, one_pad, TOP)["collided"])
    hand = one_pad.at[2].set(True)
    r = game.rewards(cfg, geo, 0.07, 1, hand, one_pad, TOP)
    assert bool(r["collided"])
    assert float(r["r1"]) == pytest.approx(float(closing["r1"]) + cfg.p_coll, abs=1e-6)
    # past the closing window a closed gripper pushing with its pads is ramming
    late = cfg.grasp_settle_steps + 1
    assert bool(game.rewards(cfg, geo, 0.07, late, one_pad, one_pad, TOP)["collided"])


def test_collision_rule_open_pads_frees_an_open_jaws_pads_only():
    spec, free = EnvConfig(), EnvConfig.from_dict({"collision_rule": "open_pads"})
    geo = _geo([0.4, 0.02, 0.09], [0.4, 0.0, 0.07])
    one_pad = NO_CONTACT.at[0].set(True)
    hand = one_pad.at[2].set(True)
    late = spec.grasp_settle_steps + 1
    for touch, closed_for, charged in ((one_pad, 0, False), (PADS, 0, False), (hand, 0, True),
                                       (one_pad, late, True)):
        a = game.rewards(spec, geo, 0.07, closed_for, touch, touch, TOP)
        b = game.rewards(free, geo, 0.07, closed_for, touch, touch, TOP)
        # the reported collision is SPEC's under either rule; only the penalty differs
        assert bool(a["collided"]) and bool(b["collided"]), (touch, closed_for)
        want = float(a["r1"]) - (0.0 if charged else spec.p_coll)
        assert float(b["r1"]) == pytest.approx(want, abs=1e-6), (touch, closed_for)
    with pytest.raises(ValueError, match="collision_rule"):
        EnvConfig.from_dict({"collision_rule": "never"})


def test_collision_rule_gentle_pads_charges_open_pads_that_shove():
    free, gentle = (EnvConfig.from_dict({"collision_rule": r}) for r in ("open_pads", "gentle_pads"))
    geo = _geo([0.4, 0.02, 0.09], [0.4, 0.0, 0.07])
    one_pad = NO_CONTACT.at[0].set(True)
    hand = one_pad.at[2].set(True)
    still, shoved = 0.5 * gentle.pad_slide_max, 2.0 * gentle.pad_slide_max
    for touch, slide, charged in ((one_pad, still, False), (one_pad, shoved, True), (hand, still, True)):
        a = game.rewards(free, geo, 0.07, 0, touch, touch, TOP, slide)
        b = game.rewards(gentle, geo, 0.07, 0, touch, touch, TOP, slide)
        # open_pads charges the hand only; gentle_pads also pads that make the object slide
        want = float(a["r1"]) + (gentle.p_coll if charged and touch is one_pad else 0.0)
        assert float(b["r1"]) == pytest.approx(want, abs=1e-6), (slide, charged)
    with pytest.raises(ValueError, match="pad_slide_max"):
        EnvConfig.from_dict({"pad_slide_max": 0.0})


def test_slide_speed_is_zero_for_an_object_riding_a_turning_plate():
    lay = Layout(nq=19, nv=18, nu=12)
    qpos = jnp.zeros(19).at[lay.obj_pos].set(jnp.array([0.5, 0.1, 0.07]))
    xy, _ = game.plate_pose(qpos, lay)
    r = jnp.array([0.5, 0.1]) - xy
    w, vp = 0.8, jnp.array([0.1, -0.05])
    qvel = jnp.zeros(18).at[lay.plate_v].set(jnp.array([vp[0], vp[1], w]))
    riding = qvel.at[lay.obj_v].set(jnp.array([vp[0] - w * r[1], vp[1] + w * r[0], 0.0]))
    assert float(game.slide_speed(lay, qpos, riding)) == pytest.approx(0.0, abs=1e-6)
    pushed = riding.at[lay.obj_v.start].add(0.2)
    assert float(game.slide_speed(lay, qpos, pushed)) == pytest.approx(0.2, abs=1e-6)


def test_success_fall_and_vanilla():
    cfg = EnvConfig()
    lifted = _geo([0.4, 0.0, 0.16], [0.4, 0.0, 0.07 + cfg.lift_height + 0.001])
    won = game.rewards(cfg, lifted, 0.07, 1, PADS, PADS, TOP)
    assert bool(won["success"]) and float(won["r1"]) == pytest.approx(cfg.r_success)
    # the mover: SPEC's -P_dis + P_close on the success step too, plus mover_r_success if set
    assert float(won["r2"]) == pytest.approx(float(won["d12"]) - cfg.d_safe, abs=1e-6)
    charged = game.rewards(dataclasses.replace(cfg, mover_r_success=-10.0), lifted, 0.07, 1, PADS, PADS, TOP)
    assert float(charged["r2"]) == pytest.approx(float(won["r2"]) - 10.0, abs=1e-6)
    assert float(charged["r1"]) == pytest.approx(cfg.r_success)
    r = game.rewards(cfg, lifted, 0.07, 0, PADS, PADS, TOP)  # gripper open: not a grasp
    assert float(game.rewards(dataclasses.replace(cfg, mover_r_success=-10.0), lifted, 0.07, 0, PADS, PADS,
                              TOP)["r2"]) == pytest.approx(float(r["r2"]), abs=1e-6)  # no success: no charge
    assert not bool(r["success"])
    fallen = _geo([0.4, 0.0, 0.3], [0.7, 0.0, -0.15])
    r = game.rewards(cfg, fallen, 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    assert bool(r["fell"]) and float(r["r1"]) == pytest.approx(cfg.p_out)
    # mover_r_fell charges the mover on a fall only, mover_r_success on a success only
    fell_charged = game.rewards(dataclasses.replace(cfg, mover_r_fell=-10.0), fallen, 0.07, 0, NO_CONTACT,
                                NO_CONTACT, TOP)
    assert float(fell_charged["r2"]) == pytest.approx(float(r["r2"]) - 10.0, abs=1e-6)
    won_fell_charged = game.rewards(dataclasses.replace(cfg, mover_r_fell=-10.0), lifted, 0.07, 1, PADS, PADS, TOP)
    assert float(won_fell_charged["r2"]) == pytest.approx(float(won["r2"]), abs=1e-6)
    van = dataclasses.replace(cfg, reward="vanilla", mover_reward="zero_sum")
    geo = _geo([0.41, 0.0, 0.09], [0.4, 0.0, 0.07])  # inside the box: vanilla has no R_b
    r = game.rewards(van, geo, 0.07, 0, NO_CONTACT, NO_CONTACT, TOP)
    assert float(r["r1"]) == pytest.approx(-float(r["d12"]), abs=1e-6)
    assert float(r["r2"]) == pytest.approx(-float(r["r1"]), abs=1e-6)


class Rammer:
    """Scripted bully: above a point 0.16 m beside the object, down to 6 cm, then through it along y
    (towards the middle of the workspace, so the robot's area never stops the push)."""

    def __init__(self, s):
        opos = np.asarray(s.game.qpos[:, Layout.obj_pos])
        self.dir = np.where(opos[:, 1] > 0, -1.0, 1.0)
        self.side = opos - 0.16 * self.dir[:, None] * np.array([0.0, 1.0, 0.0])
        self.side[:, 2] = 0.06
        self.phase = np.zeros(len(opos), int)  # 0 over the side point, 1 descend, 2 push

    def __call__(self, s):
        tcp = np.asarray(s.game.cmd_pos)
        high = self.side.copy()
        high[:, 2] = 0.25
        target = np.where((self.phase == 0)[:, None], high, self.side)
        err = np.linalg.norm(target - tcp, axis=1)
        self.phase = np.where((self.phase < 2) & (err < 0.005), self.phase + 1, self.phase)
        d = (target - tcp) / 0.0075
        # push along y, steering in x after the object (it may turn or tip while pushed)
        opos = np.asarray(s.game.qpos[:, Layout.obj_pos])
        steer = np.clip((opos[:, 0] - tcp[:, 0]) / 0.0075, -1.0, 1.0)
        push = np.stack([steer, self.dir, np.zeros_like(steer)], 1)
        d = np.where((self.phase == 2)[:, None], push, d)
        d = d * np.minimum(1.0, 1.0 / (np.linalg.norm(d, axis=1, keepdims=True) + 1e-9))
        R = jax.vmap(quat_to_mat)(s.game.qpos[:, Layout.obj_quat])
        yaw = np.asarray(jax.vmap(game.yaw_of)(R))
        c, sn = np.cos(-yaw), np.sin(-yaw)
        d_obj = np.stack([c * d[:, 0] - sn * d[:, 1], sn * d[:, 0] + c * d[:, 1], d[:, 2]], 1)
        n = len(d)
        return jnp.asarray(np.concatenate([d_obj, np.zeros((n, 1)), -np.ones((n, 1))], 1), jnp.float32)


def test_ramming_pushes_the_object_off(native_env):
    env = native_env
    names = ["sugar_box", "mustard_bottle", "rubiks_cube", "power_drill"]
    ids = jnp.asarray([objects.NAMES.index(n) for n in names], jnp.int32)
    n = len(names)
    cells = env.cells(n).replace(obj=ids, ratio_lo=jnp.zeros(n), ratio_hi=jnp.zeros(n))
    s = env.reset(jax.random.key(3), cells=cells)
    ram = Rammer(s)
    fell = np.zeros(n, bool)
    collided = np.zeros(n, bool)
    reward_at_fall = np.zeros(n)
    for _ in range(250):
        s = env.step(s, ram(s))
        f = np.asarray(s.game.fell) & ~fell
        reward_at_fall[f] = np.asarray(s.game.reward_robot)[f]
        collided |= np.asarray(s.game.collided) & ~fell
        fell |= f
        if fell.all():
            break
    assert fell.all(), f"a robot that rams the object must push it off the plate: {dict(zip(names, fell))}"
    assert collided.all(), "ramming is a robot-object collision"
    np.testing.assert_allclose(reward_at_fall, env.cfg.p_out)


def test_same_seed_same_rollout(native_env):
    env = native_env

    def roll(seed):
        s = env.reset(jax.random.key(seed), batch=4)
        out = []
        for i in range(15):
            a = jax.random.uniform(jax.random.key(100 + i), (4, 5), minval=-1, maxval=1)
            s = env.step(s, a)
            out.append(np.asarray(s.game.obs_robot))
        return np.stack(out), np.asarray(s.game.qpos)

    a, qa = roll(7)
    b, qb = roll(7)
    c, _ = roll(8)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(qa, qb)
    assert not np.allclose(a, c)


def test_robot_stays_in_its_area(native_env):
    env = native_env
    s = env.reset(jax.random.key(5), batch=8)
    lo, hi = np.asarray(env.cfg.robot_area_low), np.asarray(env.cfg.robot_area_high)
    for i in range(40):
        a = jnp.tile(jnp.array([[1.0, 1.0, -1.0, 1.0, 1.0]]), (8, 1))  # push out of the area
        s = env.step(s, a)
        cmd = np.asarray(s.game.cmd_pos)
        assert np.all(cmd >= lo - 1e-6) and np.all(cmd <= hi + 1e-6)


def test_diverged_physics_truncates_the_episode_with_zero_rewards(native_env):
    env = native_env
    s = env.reset(jax.random.key(0), batch=1)
    g = jax.tree.map(lambda x: x[0], s.game)
    c = jnp.zeros(len(game.CONTACT_SENSORS), bool)
    for qpos, qvel in [(g.qpos.at[0].set(jnp.nan), g.qvel), (g.qpos, g.qvel.at[3].set(1e4))]:
        n = game.advance(env.statics, g, qpos, qvel, c, c)
        assert bool(n.diverged) and bool(n.truncated) and not bool(n.terminated) and not bool(n.success)
        assert float(n.reward_robot) == 0.0 and float(n.reward_mover) == 0.0
        assert np.isfinite(np.asarray(n.obs_robot)).all() and np.isfinite(np.asarray(n.obs_mover)).all()
        np.testing.assert_array_equal(np.asarray(n.qpos), np.asarray(g.qpos))  # the last finite state
    n = game.advance(env.statics, g, g.qpos, g.qvel, c, c)
    assert not bool(n.diverged) and not bool(n.truncated)


def test_target_actions_grasp_every_object_and_auto_lift_carries_it(native_env):
    """The learned robot's action interface: "hover above the object's grasp, descend to it,
    close" is three constant target actions (from the object table's grasp), and the closed
    gripper holding the object lifts it (auto_lift). With auto_lift off the same actions never
    lift the object: success comes from the grasp primitive, not from the target actions.
    (The power drill's handle grasp sits at the floor of the robot area, where the IK leaves a
    2 cm error that open-loop constant targets do not correct; the oracle's closed loop does.)"""
    objs = [o for o in objects.OBJECTS if o.name != "power_drill"]
    n = len(objs)
    grasp_pos = np.array([o.grasp_pos for o in objs])
    grasp_yaw = np.array([o.grasp_yaw for o in objs])
    half_z = np.array([o.half[2] for o in objs])
    ids = jnp.asarray([objects.NAMES.index(o.name) for o in objs], jnp.int32)
    cfg = native_env.cfg
    lo, hi = cfg.target_z
    a = np.zeros((n, 5), np.float32)
    a[:, :2] = grasp_pos[:, :2] / cfg.target_xy
    a[:, 2] = 2 * (grasp_pos[:, 2] - half_z - lo) / (hi - lo) - 1
    # the jaw is symmetric under a half turn: the grasp's yaw about the offset, within ±90°
    a[:, 3] = ((grasp_yaw - cfg.target_yaw_offset + np.pi / 2) % np.pi - np.pi / 2) / cfg.target_yaw

    def run(env):
        cells = env.cells(n).replace(obj=ids, ratio_lo=jnp.zeros(n), ratio_hi=jnp.zeros(n))
        s = env.reset(jax.random.key(0), cells=cells)
        conv = jax.jit(env.robot_action)
        success, lifted = np.zeros(n, bool), np.zeros(n)
        for t in range(150):
            act = a.copy()
            act[:, 2] = np.where(t < 40, 0.4, a[:, 2])
            act[:, 4] = 1.0 if t < 80 else -1.0
            s = env.step(s, conv(s.game, jnp.asarray(act)))
            success |= np.asarray(s.game.success)
            z = np.asarray(s.game.qpos[:, env.layout.obj_pos][:, 2] - s.game.obj_z0)
            lifted = np.maximum(lifted, np.where(np.asarray(s.game.t) > 0, z, 0.0))
        return success, lifted

    success, _ = run(native_env)
    assert success.all(), dict(zip([o.name for o in objs], success))
    no_lift = native_env.__class__(dataclasses.replace(cfg, auto_lift=False), backend="native")
    success, lifted = run(no_lift)
    assert not success.any() and (lifted < 0.02).all(), lifted


def test_a_close_command_commits_to_the_settle_steps(native_env):
    """One close command (g <= 0) amid open ones closes the gripper for grasp_settle_steps
    control steps (a whole grasp attempt); without auto_lift the gripper follows g at once."""
    def grips(env):
        s = env.reset(jax.random.key(0), 1)
        out = []
        for t in range(10):
            act = np.zeros((1, 5), np.float32)
            act[:, 4] = -1.0 if t == 2 else 1.0
            s = env.step(s, jnp.asarray(act))
            out.append(float(s.game.grip[0]))
        return out

    k = native_env.cfg.grasp_settle_steps
    assert k >= 2
    assert grips(native_env) == [1.0, 1.0] + [0.0] * k + [1.0] * (8 - k)
    no_lift = native_env.__class__(dataclasses.replace(native_env.cfg, auto_lift=False), backend="native")
    assert grips(no_lift) == [1.0, 1.0, 0.0] + [1.0] * 7


def test_target_yaw_sets_how_far_theta_turns_the_jaw(native_env):
    env = native_env
    g = jax.tree.map(lambda x: x[0], env.reset(jax.random.key(4), batch=1).game)
    yaw_o = game.yaw_of(quat_to_mat(g.qpos[Layout.obj_quat]))
    g = g.replace(cmd_yaw=yaw_o + np.pi / 2 - 0.01)  # near the 90° jaw, so the yaw rate is not clipped
    wide = dataclasses.replace(env.statics, cfg=dataclasses.replace(env.cfg, target_yaw=np.pi))
    a = lambda th: jnp.asarray([0.1, -0.2, 0.3, th, 1.0], jnp.float32)
    # θ = 0.5 with target_yaw = π aims where θ = 1 does with the default π/2 (a 90° jaw)
    np.testing.assert_allclose(game.target_action(wide, g, a(0.5)), game.target_action(env.statics, g, a(1.0)), atol=1e-5)
    assert not np.allclose(game.target_action(wide, g, a(0.5)), game.target_action(env.statics, g, a(0.5)), atol=1e-3)
    # the default offset of π/4 puts the 90° jaw at θ = 0.5, where no offset needs θ = 1
    assert env.cfg.target_yaw_offset == pytest.approx(np.pi / 4)
    bare = dataclasses.replace(env.statics, cfg=dataclasses.replace(env.cfg, target_yaw_offset=0.0))
    np.testing.assert_allclose(game.target_action(env.statics, g, a(0.5)), game.target_action(bare, g, a(1.0)), atol=1e-5)
    with pytest.raises(ValueError, match="target_yaw"):
        EnvConfig.from_dict({"target_yaw": 0.0})
    with pytest.raises(ValueError, match="target_yaw_offset"):
        EnvConfig.from_dict({"target_yaw_offset": 4.0})


def test_a_policy_is_read_with_its_own_action_keys(native_env):
    env = native_env
    cfg = env.cfg
    assert cfg.with_action_reading({}) is cfg and cfg.with_action_reading({"reward": "vanilla"}) is cfg
    # a policy trained before the offset became the default
    reading = cfg.with_action_reading({"target_yaw_offset": 0.0, "reward": "vanilla", "substeps": 3})
    # only the action keys count: rewards and physics stay the evaluation's own
    assert reading.target_yaw_offset == 0.0 and (reading.reward, reading.substeps) == (cfg.reward, cfg.substeps)
    gm = env.reset(jax.random.key(5), batch=2).game
    a = lambda th: jnp.tile(jnp.asarray([0.1, -0.2, 0.3, th, 1.0], jnp.float32), (2, 1))
    np.testing.assert_allclose(env.robot_action(gm, a(1.0), reading), env.robot_action(gm, a(0.5)), atol=1e-5)
    with pytest.raises(ValueError, match="target_yaw"):
        cfg.with_action_reading({"target_yaw": 0.0})


def test_a_heading_mover_drives_the_plate_at_its_bound_and_scripted_movers_ignore_it(native_env):
    from jax_env.env import Env
    heading = Env(dataclasses.replace(native_env.cfg, mover_action="heading"), backend="native")
    cells = native_env.cells(3).replace(ratio_lo=jnp.full(3, 0.3), ratio_hi=jnp.full(3, 0.3))
    a_r = jnp.zeros((3, 5))
    a_m = jnp.array([[0.1, 0.0, 0.2], [0.0, -0.01, 0.0], [0.0, 0.0, -0.5]])  # slow, slower, none
    for env in (native_env, heading):
        s = env.reset(jax.random.key(0), cells=cells)
        v_max = np.asarray(s.game.ratio) * env.cfg.robot_speed
        _, ctrl = env._pre(s.game, a_r, a_m, False)
        speed = np.linalg.norm(np.asarray(ctrl)[:, -3:-1], axis=1)
        if env is heading:  # a direction at the bound; no direction, no motion; yaw as given
            np.testing.assert_allclose(speed[:2], v_max[:2], rtol=1e-4)
            assert speed[2] == 0.0
        else:
            np.testing.assert_allclose(speed[:2], [0.1 * v_max[0], 0.01 * v_max[1]], rtol=1e-4)
        np.testing.assert_allclose(np.asarray(ctrl)[:, -1], np.asarray(a_m[:, 2]) * 0.3 * env.cfg.mover_yaw_rate,
                                   rtol=1e-5)
        # the scripted patterns move the same under either setting
        _, scripted = env._pre(s.game, a_r, None, True)
        if env is native_env:
            ref = np.asarray(scripted)
    np.testing.assert_allclose(np.asarray(scripted), ref, rtol=1e-6, atol=1e-7)
