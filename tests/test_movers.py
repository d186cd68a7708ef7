"""Scripted movers: inside the mover area, within the speed bound, user trajectories validated."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jax_env import movers
from jax_env.config import EnvConfig, PATTERNS, speed_interval
from jax_env.scene import Layout, PLATE_BASE

SCRIPTED = [p for p in PATTERNS if p != "trajectory"]


def _kinematic_rollout(cfg: EnvConfig, pattern: str, seeds: int, test_rotation: bool, traj=None):
    """Many seeds of one pattern at speed ratios in (0, 1]: (xy, actions, v_max, yaw_max)."""
    pid = jnp.asarray(movers.PATTERN_ID[pattern])

    def episode(key):
        k0, k1 = jax.random.split(key)
        poses, a, st = movers.kinematic_rollout(cfg, pid, 1.0 - jax.random.uniform(k0), k1, traj)
        n = poses.shape[0]
        return poses[:, :2], a, jnp.full(n, st.v_max), jnp.full(n, st.yaw_max)

    return jax.jit(jax.vmap(episode))(jax.random.split(jax.random.key(11), seeds))


@pytest.mark.parametrize("test_rotation", [False, True])
@pytest.mark.parametrize("pattern", SCRIPTED)
def test_pattern_inside_area_and_speed_bound(pattern, test_rotation):
    cfg = EnvConfig(test_rotation=test_rotation)
    xy, a, v_max, yaw_max = (np.asarray(x) for x in _kinematic_rollout(cfg, pattern, 256, test_rotation))
    lo, hi = np.asarray(cfg.mover_area_low), np.asarray(cfg.mover_area_high)
    assert np.all(xy >= lo - 1e-5) and np.all(xy <= hi + 1e-5), f"{pattern} leaves the mover area"
    speed = np.linalg.norm(a[..., :2], axis=-1)
    assert np.all(speed <= 1.0 + 1e-5), f"{pattern} exceeds its speed bound"
    assert np.all(np.abs(a[..., 2]) <= 1.0 + 1e-5)
    np.testing.assert_allclose(v_max[:, 0], yaw_max[:, 0] / cfg.mover_yaw_rate * cfg.robot_speed, rtol=1e-5)
    # the plate actually moves (the pattern is not degenerate)
    travelled = np.linalg.norm(xy[:, -1] - xy[:, 0], axis=-1) + np.linalg.norm(xy[:, 150] - xy[:, 0], axis=-1)
    assert np.median(travelled) > 0.02


def test_train_rotation_is_constant_and_test_rotation_is_gaussian():
    for rot, const in ((False, True), (True, False)):
        cfg = EnvConfig(test_rotation=rot)
        _, a, _, _ = (np.asarray(x) for x in _kinematic_rollout(cfg, "line", 16, rot))
        spread = np.std(a[:, :, 2], axis=1)
        assert (np.max(spread) < 1e-6) == const


def test_speed_intervals():
    assert speed_interval(1) == (0.0, 0.1) and speed_interval(10) == (0.9, 1.0)
    with pytest.raises(ValueError):
        speed_interval(11)


def test_plate_stays_in_area_in_the_physics(native_env):
    env = native_env
    lo, hi = np.asarray(env.cfg.mover_area_low), np.asarray(env.cfg.mover_area_high)
    n = 2 * len(SCRIPTED)
    pats = jnp.asarray([movers.PATTERN_ID[p] for p in SCRIPTED] * 2, jnp.int32)
    cells = env.cells(n, ratio=(0.8, 1.0)).replace(pattern=pats)
    s = env.reset(jax.random.key(2), cells=cells)
    idle = jnp.zeros((n, 5)).at[:, 4].set(1.0)
    for _ in range(120):
        s = env.step(s, idle)
        xy = np.asarray(s.game.qpos[:, Layout.plate_q][:, :2]) + PLATE_BASE
        assert np.all(xy >= lo - 2e-3) and np.all(xy <= hi + 2e-3)
        v = np.linalg.norm(np.asarray(s.game.qvel[:, Layout.plate_v][:, :2]), axis=1)
        assert np.all(v <= np.asarray(s.game.ratio) * env.cfg.robot_speed * 1.15 + 1e-3)


# ----------------------------------------------------------------------------- trajectory files
def _write(tmp_path, text: str):
    p = tmp_path / "traj.csv"
    p.write_text(text)
    return p


def test_trajectory_file_is_followed(tmp_path):
    cfg = EnvConfig()
    ts = np.arange(0, 16.0, 0.5)
    rows = "\n".join(f"{t},{0.4 + 0.1 * np.sin(t / 2)},{0.2 * np.cos(t / 3)},{0.1 * t}" for t in ts)
    arr = movers.load_trajectory(_write(tmp_path, "t,x,y,yaw\n" + rows + "\n"), cfg)
    tr = movers.stack_trajectories([arr])
    cfg_slow = EnvConfig()
    xy, a, v_max, _ = (np.asarray(x) for x in _kinematic_rollout(cfg_slow, "trajectory", 4, False, tr))
    # at full speed ratio the plate tracks the file's poses closely
    fast = np.argmax(v_max[:, 0])
    ref = np.stack([np.interp(np.arange(300) * 0.05, arr[:, 0], arr[:, 1]),
                    np.interp(np.arange(300) * 0.05, arr[:, 0], arr[:, 2])], 1)
    assert v_max[fast, 0] > 0.1
    assert np.max(np.abs(xy[fast] - ref)) < 0.02


@pytest.mark.parametrize("text, message", [
    ("t,x,y,yaw\n0,0.4,0,0\n1,0.4,zero,0\n", ":3: not a number"),
    ("0,0.4,0,0\n0,0.41,0,0\n", ":2: time 0.0 does not increase"),
    ("0,0.4,0,0\n1,0.9,0,0\n", ":2: pose (0.9, 0.0) outside the mover area"),
    ("0,0.4,0\n", ":1: expected 4 columns"),
    ("-1,0.4,0,0\n0,0.4,0,0\n", ":1: time must start at or after 0"),
    ("0,0.4,0,nan\n1,0.4,0,0\n", ":1: non-finite value"),
    ("t,x,y,yaw\n0,0.4,0,0\n", "at least 2 poses"),
])
def test_trajectory_file_errors(tmp_path, text, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        movers.load_trajectory(_write(tmp_path, text), EnvConfig())
