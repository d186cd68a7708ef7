"""Self-play rollouts on the MJX game (CPU, tiny batch): shapes, the episode bookkeeping, and a
learner update on real experience for both agents."""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import numpy as np

from jax_env import learner, selfplay
from jax_env.config import EnvConfig
from jax_env.env import Env
from jax_env.learner import LearnerConfig


def test_rollout_against_scripted_movers():
    env = Env(EnvConfig(max_steps=300), backend="mjx", patterns=("line", "circle"))
    cfg = LearnerConfig(network="mlp", hidden=(16,), history=2)
    robot = learner.init(jax.random.key(0), cfg, 37, 5)
    s = env.reset(jax.random.key(1), batch=2)
    c = selfplay.init_carry(s, robot, None)
    c, seg_r, seg_m, stats = jax.jit(functools.partial(selfplay.rollout, env), static_argnames=("steps",))(
        robot, None, c, jax.random.key(2), steps=4)
    assert seg_m is None and c.mover is None
    plate = np.asarray(c.env.game.qpos[:, 9:11] - s.game.qpos[:, 9:11])
    assert np.all(np.linalg.norm(plate, axis=1) > 0) or np.all(np.asarray(s.game.ratio) == 0)
    assert int(stats["episodes"]) == 0 and np.asarray(seg_r.done_prev)[0].all()


def test_adversarial_mjx_rollout_updates_both_agents_and_the_native_rollout_matches_it():
    """The adversarial rollout on the MJX game: shapes, episode bookkeeping, a learner update on
    its experience for both agents. The CPU training path (NativeRollout: MuJoCo's C physics,
    Python-stepped) gives the same segments: same bookkeeping exactly, the same rewards to the two
    engines' tolerance. (One test, so the MJX rollout is compiled once.)"""
    cfg = LearnerConfig(network="lstm", hidden=(32,), lstm_units=16, epochs=1, minibatches=1)
    B, T = 3, 8
    robot = learner.init(jax.random.key(0), cfg, 37, 5)
    mover = learner.init(jax.random.key(1), cfg, 40, 3)
    segs = {}
    for backend in ("mjx", "native"):
        env = Env(EnvConfig(max_steps=6), backend=backend)
        c = selfplay.init_carry(env.reset(jax.random.key(2), batch=B), robot, mover)
        if backend == "mjx":
            roll = jax.jit(functools.partial(selfplay.rollout, env), static_argnames=("steps",))
            c, seg_r, seg_m, stats = roll(robot, mover, c, jax.random.key(3), steps=T)
        else:
            c, seg_r, seg_m, stats = selfplay.NativeRollout(env, train_mover=True)(robot, mover, c, jax.random.key(3), T)
            assert isinstance(c.env.phys, np.ndarray) and c.env.phys.dtype == np.float64
        segs[backend] = (seg_r, seg_m, stats)
    (r_j, m_j, s_j), (r_n, m_n, s_n) = segs["mjx"], segs["native"]
    assert r_j.obs.shape == (T, B, 37) and m_j.obs.shape == (T, B, 40)
    assert r_j.raw.shape == (T, B, 5) and m_j.raw.shape == (T, B, 3)
    # episodes of 6 steps: the first step starts one, the 7th starts the next
    dp = np.asarray(r_j.done_prev)
    assert dp[0].all() and dp[6].all() and not dp[1:6].any()
    assert int(s_j["episodes"]) == B and float(s_j["episode_length"]) == 6.0
    assert float(s_j["fall_rate"]) == 0.0  # all ended at the step limit, 6 steps from the object
    assert np.all(np.isfinite(np.asarray(r_j.reward))) and np.all(np.isfinite(np.asarray(m_j.reward)))
    robot2, m_r = learner.update(robot, r_j, jax.random.key(4), 0.96)
    _, m_m = learner.update(mover, m_j, jax.random.key(5), 0.99)
    assert all(np.isfinite(float(v)) for v in {**m_r, **m_m}.values())
    changed = jax.tree.map(lambda a, b: bool(jnp.any(a != b)), robot.params, robot2.params)
    assert any(jax.tree.leaves(changed))
    for a, b in ((r_j, r_n), (m_j, m_n)):
        assert a.obs.shape == b.obs.shape and a.raw.shape == b.raw.shape
        np.testing.assert_array_equal(np.asarray(a.done_prev), np.asarray(b.done_prev))
        np.testing.assert_array_equal(np.asarray(a.truncated), np.asarray(b.truncated))
        np.testing.assert_allclose(np.asarray(a.reward), np.asarray(b.reward), atol=5e-3)
    assert int(s_j["episodes"]) == int(s_n["episodes"]) == B


def test_a_mixed_opponent_keeps_scripted_slots_out_of_the_movers_segment():
    """`scripted_slots=1` (run.scripted_share): slot 0's plate follows its scripted pattern
    exactly as in a rollout without a mover, the other slots are the learned mover's exactly as
    in a rollout without scripted slots, and the mover's segment holds only those."""
    cfg = LearnerConfig(network="lstm", hidden=(32,), lstm_units=16, epochs=1, minibatches=1)
    B, T = 3, 8
    env = Env(EnvConfig(max_steps=6), backend="native")
    robot = learner.init(jax.random.key(0), cfg, 37, 5)
    mover = learner.init(jax.random.key(1), cfg, 40, 3)
    s = env.reset(jax.random.key(2), batch=B)
    out = {}
    for name, m, k in (("mixed", mover, 1), ("learned", mover, 0), ("scripted", None, 0)):
        c = selfplay.init_carry(s, robot, m)
        out[name] = selfplay.NativeRollout(env, train_mover=m is not None, scripted_slots=k)(
            robot, m, c, jax.random.key(3), T)
    _, r_mix, m_mix, st_mix = out["mixed"]
    _, r_learned, m_learned, _ = out["learned"]
    _, r_scripted, _, _ = out["scripted"]
    assert m_mix.obs.shape == (T, B - 1, 40) and m_mix.bootstrap.shape == (B - 1,)
    assert jax.tree.map(lambda x: x.shape[0], m_mix.carry0) == (B - 1, B - 1)
    # equal up to float32 rounding (differently compiled functions); the two movers by more than 1e-4
    same = functools.partial(np.testing.assert_allclose, rtol=0, atol=1e-6)
    same(np.asarray(r_mix.obs[:, 0]), np.asarray(r_scripted.obs[:, 0]))
    same(np.asarray(r_mix.obs[:, 1:]), np.asarray(r_learned.obs[:, 1:]))
    assert np.abs(np.asarray(r_learned.obs[:, 0] - r_scripted.obs[:, 0])).max() > 1e-4
    for f in ("obs", "raw", "logp", "reward", "done_prev"):
        same(np.asarray(getattr(m_mix, f)), np.asarray(getattr(m_learned, f))[:, 1:])
    assert "success_rate_mover" in st_mix
    mover2, m = learner.update(mover, m_mix, jax.random.key(4), 0.9)
    assert all(np.isfinite(float(v)) for v in m.values())


def test_a_residual_mover_bends_the_scripted_pattern_within_the_speed_bound():
    """`env.mover_base = "scripted"`: a learned action of zero leaves each plate on its scripted
    pattern exactly as a step without a mover; a full action bends it, and the plate's commanded
    speed stays within the episode's bound."""
    B = 4
    plain = Env(EnvConfig(max_steps=6), backend="native")
    env = Env(EnvConfig(max_steps=6, mover_base="scripted", mover_residual=1.0), backend="native")
    s = env.reset(jax.random.key(2), cells=env.cells(B, ratio=(0.3, 0.5)))
    a_r = jnp.zeros((B, 5))
    scripted = plain.step(s, a_r)
    zero = env.step(s, a_r, jnp.zeros((B, 3)))
    full = env.step(s, a_r, jnp.ones((B, 3)))
    np.testing.assert_allclose(np.asarray(zero.game.qpos), np.asarray(scripted.game.qpos), rtol=0, atol=1e-9)
    _, ctrl_s = plain._pre_j(s.game, a_r, None, scripted=True)
    _, ctrl_f = env._pre_j(s.game, a_r, jnp.ones((B, 3)), scripted=False)
    assert np.abs(np.asarray(full.game.qpos[:, 9:12] - scripted.game.qpos[:, 9:12])).max() > 1e-4
    # the plate's commanded velocity (the last 3 controls) over the speed bound stays within 1
    v = np.asarray(ctrl_f)[:, -3:-1] / (np.asarray(s.game.ratio)[:, None] * env.cfg.robot_speed + 1e-9)
    assert np.linalg.norm(v, axis=1).max() <= 1.0 + 1e-5
    assert not np.allclose(np.asarray(ctrl_f), np.asarray(ctrl_s))


def test_a_steering_mover_turns_the_scripted_pattern_at_its_speed():
    """`env.mover_base = "steer"`: the bent plate moves at its scripted pattern's speed, in
    another direction; with "scripted" a bend against the pattern slows it (to half, at 0.5)."""
    B = 4
    plain = Env(EnvConfig(max_steps=6), backend="native")
    s = plain.reset(jax.random.key(2), cells=plain.cells(B, ratio=(0.3, 0.5)))
    a_r = jnp.zeros((B, 5))
    bound = np.asarray(s.game.ratio)[:, None] * plain.cfg.robot_speed

    def plate_v(env, a_m):
        _, ctrl = env._pre_j(s.game, a_r, a_m, scripted=a_m is None)
        return np.asarray(ctrl)[:, -3:-1] / bound

    v_s = plate_v(plain, None)
    against = jnp.concatenate([-jnp.asarray(v_s), jnp.zeros((B, 1))], axis=1)
    speed = lambda v: np.linalg.norm(v, axis=1)
    assert speed(v_s).min() > 0.9
    envs = {base: Env(EnvConfig(max_steps=6, mover_base=base, mover_residual=0.5), backend="native")
            for base in ("scripted", "steer")}
    for base, want in (("scripted", 0.5), ("steer", 1.0)):
        np.testing.assert_allclose(speed(plate_v(envs[base], against)), want * speed(v_s), rtol=1e-4)
    v_t = plate_v(envs["steer"], jnp.ones((B, 3)))
    np.testing.assert_allclose(speed(v_t), speed(v_s), rtol=1e-4)
    assert np.abs(v_t - v_s).max() > 0.1


def test_pool_slots_play_the_frozen_opponent_and_stay_out_of_the_movers_segment():
    """`pool_slots=1` after `scripted_slots=1` (run.pool_share, fictitious self-play): slot 1's
    plate follows the frozen opponent exactly as a rollout whose mover is that opponent, slot 2
    the learning mover exactly as without pool slots, and the mover learns from slot 2 alone."""
    cfg = LearnerConfig(network="lstm", hidden=(32,), lstm_units=16, epochs=1, minibatches=1)
    B, T = 3, 8
    env = Env(EnvConfig(max_steps=6), backend="native")
    robot = learner.init(jax.random.key(0), cfg, 37, 5)
    mover = learner.init(jax.random.key(1), cfg, 40, 3)
    # another policy, its action means well away from the mover's (fresh networks' are near 0)
    opponent = learner.init(jax.random.key(7), cfg, 40, 3)
    opponent = opponent.replace(params=jax.tree.map(lambda x: 20.0 * x, opponent.params))
    s = env.reset(jax.random.key(2), batch=B)
    out = {}
    for name, m, o, p in (("pool", mover, opponent, 1), ("learned", mover, None, 0), ("opponent", opponent, None, 0)):
        c = selfplay.init_carry(s, robot, m, opponent=o is not None)
        assert (c.opponent is None) == (o is None)
        out[name] = selfplay.NativeRollout(env, train_mover=True, scripted_slots=1, pool_slots=p)(
            robot, m, c, jax.random.key(3), T, o)
    c_pool, r_pool, m_pool, st_pool = out["pool"]
    _, r_learned, m_learned, _ = out["learned"]
    _, r_opp, _, _ = out["opponent"]
    assert m_pool.obs.shape == (T, B - 2, 40) and m_pool.bootstrap.shape == (B - 2,)
    assert jax.tree.map(lambda x: x.shape[0], c_pool.opponent) == (B, B)
    same = functools.partial(np.testing.assert_allclose, rtol=0, atol=1e-6)
    same(np.asarray(r_pool.obs[:, :2]), np.asarray(r_opp.obs[:, :2]))     # scripted slot 0, opponent slot 1
    same(np.asarray(r_pool.obs[:, 2]), np.asarray(r_learned.obs[:, 2]))
    assert np.abs(np.asarray(r_learned.obs[:, 1] - r_opp.obs[:, 1])).max() > 1e-4
    for f in ("obs", "raw", "logp", "reward", "done_prev"):
        same(np.asarray(getattr(m_pool, f)), np.asarray(getattr(m_learned, f))[:, 1:])
    assert int(st_pool["episodes_pool"]) == 1 and "success_rate_pool" in st_pool and "success_rate_mover" in st_pool


def test_the_seed_flat_evaluation_gives_each_slot_its_own_seeds_policy(native_env):
    """evaluate(seeds=S) steps S copies of the slots as one flat batch, slot-major (entry i*S + s
    is slot i under seed s): each entry's action and carry are those of its own seed's policy."""
    cfg = LearnerConfig(network="lstm", hidden=(16,), lstm_units=8)
    S, n = 2, 3
    stacked = jax.vmap(lambda k: learner.init(k, cfg, 37, 5))(jax.random.split(jax.random.key(10), S))
    robots = [jax.tree.map(lambda x, i=i: x[i], stacked) for i in range(S)]
    s = native_env.reset(jax.random.key(4), batch=n)
    flat = jax.tree.map(lambda x: jnp.repeat(x, S, axis=0), s.game)
    rc = learner.init_carry(cfg, 37, n * S)
    rc = jax.tree.map(lambda x: x + jax.random.normal(jax.random.key(5), x.shape), rc)  # a carry mid-episode
    done = jnp.zeros(n * S, bool)
    k = jax.random.key(6)
    rc_flat, a_flat = selfplay._eval_act_seeds(native_env, None, stacked, S, rc, flat, done, k)
    for i in range(S):
        idx = jnp.arange(n) * S + i
        rc_i, a_i = selfplay._eval_act(native_env, None, robots[i], jax.tree.map(lambda x: x[idx], rc), s.game,
                                       done[idx], k)
        np.testing.assert_allclose(np.asarray(a_flat)[idx], np.asarray(a_i), rtol=1e-5, atol=1e-6)
        for x, y in zip(jax.tree.leaves(rc_flat), jax.tree.leaves(rc_i)):
            np.testing.assert_allclose(np.asarray(x)[idx], np.asarray(y), rtol=1e-5, atol=1e-6)
    # two seeds' policies differ, so a mixed-up layout could not pass
    assert not np.allclose(np.asarray(a_flat)[0::S], np.asarray(a_flat)[1::S])
