"""Scripted plate movers (SPEC §3): line, sine, circle (train); arc, oval, random waypoint,
random action (test); and `trajectory`, a user file of timed plate poses.

Each pattern is a pure function of a per-episode `MoverState` (randomised at reset) that returns
the plate's velocity command, normalised by the episode's speed bound so that it is the same
action a learned mover emits: `[vx, vy] / v_max` (norm <= 1) and `yaw_rate / yaw_max`.
Heading-based patterns reflect off the mover-area walls; reference-tracking patterns (oval,
random waypoint, trajectory) stay inside by construction. Everything is per environment and
vmapped by the caller.
"""

from __future__ import annotations

import csv
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from .config import PATTERNS, EnvConfig

MARGIN = 0.02  # m kept from the mover-area walls
PATTERN_ID = {p: i for i, p in enumerate(PATTERNS)}


@struct.dataclass
class MoverState:
    pattern: jax.Array     # int32
    speed: jax.Array       # m/s, this episode's plate speed
    v_max: jax.Array       # m/s, this episode's speed bound (speed_ratio * robot speed)
    yaw_max: jax.Array     # rad/s bound
    yaw_mean: jax.Array    # rad/s: constant delta-yaw (train) or Gaussian mean (test)
    yaw_std: jax.Array     # rad/s: 0 in train mode
    prm: jax.Array         # [6] pattern parameters
    heading: jax.Array
    omega: jax.Array       # heading rate (rad/s)
    mirror: jax.Array      # [2] wall reflections
    waypoint: jax.Array    # [2]
    phase: jax.Array
    counter: jax.Array     # int32
    key: jax.Array


@struct.dataclass
class Trajectories:
    """User trajectories padded to a common length: t [N, L], pose [N, L, 3], length [N]."""
    t: jax.Array
    pose: jax.Array
    length: jax.Array

    @staticmethod
    def empty() -> "Trajectories":
        return Trajectories(t=jnp.zeros((1, 2)).at[0, 1].set(1.0),
                            pose=jnp.tile(jnp.array([0.4, 0.0, 0.0]), (1, 2, 1)),
                            length=jnp.array([2], jnp.int32))


def load_trajectory(path: str | pathlib.Path, cfg: EnvConfig) -> np.ndarray:
    """Reads a CSV of timed plate poses `t,x,y,yaw` (header optional) into [L, 4].

    Errors name the file and line: a non-numeric or non-finite value, times not starting at or
    after 0 or not strictly increasing, a pose outside the mover area.
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: trajectory file not found")
    rows: list[list[float]] = []
    lo, hi = cfg.mover_area_low, cfg.mover_area_high
    with path.open(newline="") as f:
        for lineno, rec in enumerate(csv.reader(f), start=1):
            if not rec or all(not c.strip() for c in rec) or rec[0].strip().startswith("#"):
                continue
            if lineno == 1 and [c.strip().lower() for c in rec] == ["t", "x", "y", "yaw"]:
                continue
            if len(rec) != 4:
                raise ValueError(f"{path}:{lineno}: expected 4 columns t,x,y,yaw, got {len(rec)}")
            try:
                vals = [float(c) for c in rec]
            except ValueError:
                raise ValueError(f"{path}:{lineno}: not a number in {rec!r}") from None
            if not all(np.isfinite(vals)):
                raise ValueError(f"{path}:{lineno}: non-finite value in {rec!r}")
            t, x, y, _ = vals
            if rows and t <= rows[-1][0]:
                raise ValueError(f"{path}:{lineno}: time {t} does not increase (previous {rows[-1][0]})")
            if not rows and t < 0:
                raise ValueError(f"{path}:{lineno}: time must start at or after 0, got {t}")
            if not (lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]):
                raise ValueError(f"{path}:{lineno}: pose ({x}, {y}) outside the mover area "
                                 f"x {lo[0]}..{hi[0]}, y {lo[1]}..{hi[1]}")
            rows.append(vals)
    if len(rows) < 2:
        raise ValueError(f"{path}: a trajectory needs at least 2 poses, got {len(rows)}")
    return np.asarray(rows)


def stack_trajectories(trajs: list[np.ndarray]) -> Trajectories:
    if not trajs:
        return Trajectories.empty()
    L = max(len(a) for a in trajs)
    t = np.zeros((len(trajs), L)); pose = np.zeros((len(trajs), L, 3))
    for i, a in enumerate(trajs):
        n = len(a)
        t[i, :n] = a[:, 0]; pose[i, :n] = a[:, 1:]
        t[i, n:] = a[-1, 0] + np.arange(1, L - n + 1)  # padding holds the last pose
        pose[i, n:] = a[-1, 1:]
    return Trajectories(t=jnp.asarray(t, jnp.float32), pose=jnp.asarray(pose, jnp.float32),
                        length=jnp.asarray([len(a) for a in trajs], jnp.int32))


def _area(cfg: EnvConfig):
    lo = jnp.asarray(cfg.mover_area_low) + MARGIN
    hi = jnp.asarray(cfg.mover_area_high) - MARGIN
    return lo, hi


def _traj_pose(tr: Trajectories, idx: jax.Array, t: jax.Array) -> jax.Array:
    ts, ps = tr.t[idx], tr.pose[idx]
    j = jnp.clip(jnp.searchsorted(ts, t, side="right") - 1, 0, ts.shape[0] - 2)
    w = jnp.clip((t - ts[j]) / (ts[j + 1] - ts[j]), 0.0, 1.0)
    return ps[j] * (1 - w) + ps[j + 1] * w


def init(key: jax.Array, pattern: jax.Array, ratio: jax.Array, cfg: EnvConfig,
         traj: Trajectories, traj_index: jax.Array) -> tuple[MoverState, jax.Array, jax.Array]:
    """Randomises one episode of `pattern`; returns the state, the plate's start (x, y) and yaw."""
    lo, hi = _area(cfg)
    ks = jax.random.split(key, 10)
    u = lambda k, a, b, shape=(): jax.random.uniform(k, shape, minval=a, maxval=b)
    v_max = ratio * cfg.robot_speed
    speed = v_max
    yaw_max = ratio * cfg.mover_yaw_rate
    start = u(ks[0], lo, hi, (2,))
    heading = u(ks[1], -jnp.pi, jnp.pi)
    sign = jnp.where(jax.random.bernoulli(ks[2]), 1.0, -1.0)
    # pattern parameters, all drawn; each pattern reads its own
    radius_c = u(ks[3], 0.05, 0.12)                      # circle radius
    center_c = u(ks[4], lo + radius_c, hi - radius_c, (2,))
    a_sine = u(ks[5], 0.4, 1.0)                          # sine: heading amplitude (rad)
    w_sine = u(ks[6], 0.8, 2.5)                          # sine: heading frequency (rad/s)
    radius_a = u(ks[3], 0.08, 0.25)                      # arc radius
    arc = u(ks[5], jnp.pi / 3, jnp.pi)                   # arc angle
    ax = u(ks[3], 0.06, 0.12)                            # oval semi-axes
    by = u(ks[5], 0.18, 0.38)
    center_o = jnp.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2]) + u(
        ks[4], -1.0, 1.0, (2,)) * jnp.maximum(jnp.array([(hi[0] - lo[0]) / 2 - ax, (hi[1] - lo[1]) / 2 - by]), 0.0)
    phase0 = u(ks[6], -jnp.pi, jnp.pi)
    p = pattern
    prm = jnp.select(
        [p == PATTERN_ID["sine"], p == PATTERN_ID["circle"], p == PATTERN_ID["arc"], p == PATTERN_ID["oval"]],
        [jnp.array([a_sine, w_sine, 0, 0, 0, 0]),
         jnp.array([radius_c, center_c[0], center_c[1], 0, 0, 0]),
         jnp.array([radius_a, arc, 0, 0, 0, 0]),
         jnp.array([ax, by, center_o[0], center_o[1], 0, 0])],
        jnp.zeros(6))
    circle_start = center_c + radius_c * jnp.array([jnp.cos(phase0), jnp.sin(phase0)])
    oval_start = center_o + jnp.array([ax * jnp.cos(phase0), by * jnp.sin(phase0)])
    traj0 = _traj_pose(traj, traj_index, jnp.asarray(0.0))
    start = jnp.select([p == PATTERN_ID["circle"], p == PATTERN_ID["oval"], p == PATTERN_ID["trajectory"]],
                       [circle_start, oval_start, traj0[:2]], start)
    heading = jnp.where(p == PATTERN_ID["circle"], phase0 + sign * jnp.pi / 2, heading)
    yaw0 = jnp.where(p == PATTERN_ID["trajectory"], traj0[2], u(ks[7], -jnp.pi, jnp.pi))
    yaw_mean = u(ks[8], -1.0, 1.0) * yaw_max * jnp.where(cfg.test_rotation, 0.5, 1.0)
    yaw_std = jnp.where(cfg.test_rotation, 0.5 * yaw_max, 0.0)
    st = MoverState(
        pattern=jnp.asarray(pattern, jnp.int32), speed=speed, v_max=v_max, yaw_max=yaw_max,
        yaw_mean=yaw_mean, yaw_std=yaw_std, prm=prm, heading=heading,
        omega=sign * jnp.where(p == PATTERN_ID["circle"], speed / radius_c, 0.0),
        mirror=jnp.ones(2), waypoint=u(ks[9], lo, hi, (2,)),
        phase=jnp.where(p == PATTERN_ID["oval"], phase0, 0.0) * 1.0 + 0.0 * sign,
        counter=jnp.asarray(traj_index, jnp.int32), key=ks[9],
    )
    # the arc and oval directions ride in prm[4]
    st = st.replace(prm=st.prm.at[4].set(sign))
    return st, start, yaw0


def act(st: MoverState, plate_xy: jax.Array, plate_yaw: jax.Array, t: jax.Array,
        cfg: EnvConfig, traj: Trajectories) -> tuple[MoverState, jax.Array]:
    """One control step of the scripted mover: (new state, normalised action [3])."""
    dt = cfg.control_dt
    lo, hi = _area(cfg)
    s = st.speed
    time = t * dt
    p = st.pattern
    sign = st.prm[4]
    key, k1, k2, k3 = jax.random.split(st.key, 4)
    unit = lambda h: jnp.array([jnp.cos(h), jnp.sin(h)])

    # heading-based patterns
    h_sine = st.heading + st.prm[0] * jnp.sin(st.prm[1] * time)
    h_circle = st.heading + st.omega * time
    r_arc, arc = jnp.maximum(st.prm[0], 1e-3), st.prm[1]
    u_arc = jnp.mod(s * time / r_arc, 2 * arc)
    fwd = u_arc < arc
    h_arc = st.heading + sign * jnp.where(fwd, u_arc, 2 * arc - u_arc)
    v_arc = jnp.where(fwd, 1.0, -1.0) * s * unit(h_arc + sign * 0.0)
    # random action: the heading rate jumps to a new random value at random intervals
    change = st.phase <= 0
    omega_ra = jnp.where(change, jax.random.uniform(k1, (), minval=-3.0, maxval=3.0), st.omega)
    hold = jnp.where(change, jax.random.randint(k2, (), 5, 30).astype(jnp.float32), st.phase) - 1.0
    h_ra = st.heading + omega_ra * dt
    heading_v = jnp.select(
        [p == PATTERN_ID["line"], p == PATTERN_ID["sine"], p == PATTERN_ID["circle"], p == PATTERN_ID["random_action"]],
        [s * unit(st.heading), s * unit(h_sine), s * unit(h_circle), s * unit(h_ra)],
        v_arc)
    v_head = st.mirror * heading_v
    nxt = plate_xy + v_head * dt
    out = (nxt < lo) | (nxt > hi)
    mirror = jnp.where(out, -st.mirror, st.mirror)
    v_head = jnp.where(out, -v_head, v_head)

    # reference-tracking patterns
    ax, by, cx, cy = st.prm[0], st.prm[1], st.prm[2], st.prm[3]
    dpdth = jnp.sqrt((ax * jnp.sin(st.phase)) ** 2 + (by * jnp.cos(st.phase)) ** 2) + 1e-6
    th = st.phase + sign * s * dt / dpdth
    ref_oval = jnp.array([cx + ax * jnp.cos(th), cy + by * jnp.sin(th)])
    reached = jnp.linalg.norm(st.waypoint - plate_xy) < jnp.maximum(1.5 * s * dt, 0.005)
    waypoint = jnp.where(reached, jax.random.uniform(k3, (2,), minval=lo, maxval=hi), st.waypoint)
    ref_traj = _traj_pose(traj, st.counter, time + dt)
    ref = jnp.select([p == PATTERN_ID["oval"], p == PATTERN_ID["trajectory"]], [ref_oval, ref_traj[:2]],
                     plate_xy + s * dt * _safe_unit(waypoint - plate_xy))
    v_ref = (ref - plate_xy) / dt

    tracking = (p == PATTERN_ID["oval"]) | (p == PATTERN_ID["random_waypoint"]) | (p == PATTERN_ID["trajectory"])
    v = jnp.where(tracking, v_ref, v_head)
    vmax = jnp.maximum(st.v_max, 1e-9)
    v = v * jnp.minimum(1.0, vmax / (jnp.linalg.norm(v) + 1e-12))

    yaw_rate = st.yaw_mean + st.yaw_std * jax.random.normal(k1)
    traj_yaw_rate = _wrap(ref_traj[2] - plate_yaw) / dt
    yaw_rate = jnp.where(p == PATTERN_ID["trajectory"], traj_yaw_rate, yaw_rate)
    yaw_rate = jnp.clip(yaw_rate, -st.yaw_max, st.yaw_max)

    new = st.replace(
        key=key, mirror=jnp.where(tracking, st.mirror, mirror), waypoint=waypoint,
        heading=jnp.where(p == PATTERN_ID["random_action"], h_ra, st.heading),
        omega=jnp.where(p == PATTERN_ID["random_action"], omega_ra, st.omega),
        phase=jnp.select([p == PATTERN_ID["oval"], p == PATTERN_ID["random_action"]], [th, hold], st.phase),
    )
    a = jnp.concatenate([v / vmax, (yaw_rate / jnp.maximum(st.yaw_max, 1e-9))[None]])
    return new, jnp.where(st.v_max > 0, a, jnp.zeros(3))


def _safe_unit(v: jax.Array) -> jax.Array:
    return v / (jnp.linalg.norm(v) + 1e-9)


def _wrap(a: jax.Array) -> jax.Array:
    return jnp.mod(a + jnp.pi, 2 * jnp.pi) - jnp.pi


def kinematic_rollout(cfg: EnvConfig, pattern: jax.Array, ratio: jax.Array, key: jax.Array,
                      traj: Trajectories | None = None) -> tuple[jax.Array, jax.Array, MoverState]:
    """One episode of a scripted mover integrated without physics (the plate follows exactly).

    Returns the plate poses `[max_steps, 3]` (x, y, yaw) before each step, the normalised
    actions `[max_steps, 3]`, and the initial mover state (its bounds). Used by the tests and
    to make training data for DGRMA's motion predictor.
    """
    traj = traj if traj is not None else Trajectories.empty()
    st, xy, yaw = init(key, pattern, ratio, cfg, traj, jnp.asarray(0))

    def step(carry, t):
        s, xy, yaw = carry
        s, a = act(s, xy, yaw, t, cfg, traj)
        nxt = (s, xy + a[:2] * s.v_max * cfg.control_dt, yaw + a[2] * s.yaw_max * cfg.control_dt)
        return nxt, (jnp.concatenate([xy, yaw[None]]), a)

    _, (poses, actions) = jax.lax.scan(step, (st, xy, yaw), jnp.arange(cfg.max_steps))
    return poses, actions, st
