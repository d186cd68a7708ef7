"""The move-and-grasp game (SPEC §1): actions, inverse kinematics, observations, rewards,
termination and episode reset. One place for every physics backend.

All functions here act on one environment and are vmapped by `env.Env`. Physics enters only
through `qpos`, `qvel` and the robot-object contact flags, which every backend provides.
"""

from __future__ import annotations

from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from . import movers
from .config import EnvConfig
from .scene import CONTACT_SENSORS, Chain, Layout, PLATE_BASE, chain_frames, quat_to_mat, rot_z

OBS_ROBOT = 37   # tcp pos (3) + rot6d (6) + 9 keypoints in the TCP frame (27) + jaw opening (1)
OBS_MOVER = 40   # tcp pose in the plate frame (9) + 9 keypoints in the plate frame (27) + plate pose (4)
R_DOWN = np.diag([1.0, -1.0, -1.0])  # tool pointing down, yaw 0
MAX_QVEL = 100.0  # m/s or rad/s: beyond this the simulation has diverged (the arm moves < 3 rad/s)
CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)] + [[0, 0, 0]], float)
OPEN, CLOSED = 0.04, 0.0


@struct.dataclass
class Statics:
    """Constant arrays the game needs (closed over by the jitted step)."""
    half: jax.Array          # [K, 3] object OBB half extents
    q_home: jax.Array        # [7]
    part_pos: jax.Array      # [K, 3, 3] R_b's "parts" region (objects.reward_parts)
    part_half: jax.Array     # [K, 3, 3]
    chain: Any = struct.field(pytree_node=False)
    layout: Any = struct.field(pytree_node=False)
    cfg: Any = struct.field(pytree_node=False)


@struct.dataclass
class Cell:
    """What an environment slot resets to: fixed object/pattern or random (-1), a speed interval."""
    obj: jax.Array
    pattern: jax.Array
    ratio_lo: jax.Array
    ratio_hi: jax.Array
    traj: jax.Array          # index of the user trajectory for the `trajectory` pattern


@struct.dataclass
class Game:
    """The per-environment game state (everything but the physics state)."""
    qpos: jax.Array
    qvel: jax.Array
    contact_any: jax.Array   # [len(CONTACT_SENSORS)] robot-object contact at any substep of the last control step
    contact_last: jax.Array  # [len(CONTACT_SENSORS)] ... at the last substep
    obj_id: jax.Array
    ratio: jax.Array         # this episode's speed ratio
    t: jax.Array             # control steps taken in this episode
    cmd_pos: jax.Array       # [3] commanded tool-centre-point position
    cmd_yaw: jax.Array
    q_ik: jax.Array          # [7] last IK solution (warm start, joint targets)
    grip: jax.Array          # 1 open, 0 closed
    closed_for: jax.Array    # control steps the gripper has been commanded closed in a row
    obj_z0: jax.Array
    mover: movers.MoverState
    cell: Cell
    key: jax.Array
    obs_robot: jax.Array
    obs_mover: jax.Array
    reward_robot: jax.Array
    reward_mover: jax.Array
    terminated: jax.Array
    truncated: jax.Array
    success: jax.Array
    fell: jax.Array
    collided: jax.Array
    in_box: jax.Array
    d12: jax.Array
    diverged: jax.Array      # the physics blew up this step (episode truncated, rewards zero)

    @property
    def done(self) -> jax.Array:
        return self.terminated | self.truncated


# ----------------------------------------------------------------------------- kinematics
def fk_jac(ch: Chain, q: jax.Array) -> tuple[jax.Array, jax.Array, jax.Array]:
    """TCP position, rotation and the 6x7 geometric Jacobian [linear; angular]."""
    tcp, R, axes, origins = chain_frames(ch, q)
    z = jnp.stack(axes, 1)
    o = jnp.stack(origins, 1)
    jp = jnp.cross(z.T, (tcp[:, None] - o).T).T
    return tcp, R, jnp.concatenate([jp, z], 0)


def spd_solve(A: jax.Array, b: jax.Array) -> jax.Array:
    """Solves A x = b for a small symmetric positive definite A by an unrolled Cholesky.

    Elementwise code that XLA fuses: batched `jnp.linalg.solve` of 6x6 systems launches
    cuSOLVER kernels per step and was the slowest part of the whole environment step on GPU.
    """
    n = A.shape[0]
    L = [[None] * n for _ in range(n)]
    for j in range(n):
        d = A[j, j] - sum(L[j][k] * L[j][k] for k in range(j))
        L[j][j] = jnp.sqrt(jnp.maximum(d, 1e-12))
        for i in range(j + 1, n):
            L[i][j] = (A[i, j] - sum(L[i][k] * L[j][k] for k in range(j))) / L[j][j]
    y = []
    for i in range(n):  # L y = b
        y.append((b[i] - sum(L[i][k] * y[k] for k in range(i))) / L[i][i])
    x = [None] * n
    for i in reversed(range(n)):  # L^T x = y
        x[i] = (y[i] - sum(L[k][i] * x[k] for k in range(i + 1, n))) / L[i][i]
    return jnp.stack(x, 0)


def ik(st: Statics, q0: jax.Array, p_des: jax.Array, yaw_des: jax.Array) -> jax.Array:
    """Damped least squares towards a top-down TCP pose, with a null-space pull to home."""
    cfg, ch = st.cfg, st.chain
    R_des = rot_z(yaw_des) @ R_DOWN
    lam2 = cfg.ik_damping ** 2
    margin = 0.02

    def iteration(_, q):
        p, R, J = fk_jac(ch, q)
        e_rot = 0.5 * (jnp.cross(R[:, 0], R_des[:, 0]) + jnp.cross(R[:, 1], R_des[:, 1])
                       + jnp.cross(R[:, 2], R_des[:, 2]))
        e = jnp.concatenate([p_des - p, e_rot])
        A = J @ J.T + lam2 * jnp.eye(6)
        pull = 0.05 * (st.q_home - q)
        # dq = J+ e + (I - J+ J) pull, with J+ = J^T A^-1: two right-hand sides of one 6x6 solve
        y = spd_solve(A, jnp.stack([e, J @ pull], 1))
        dq = J.T @ y[:, 0] + pull - J.T @ y[:, 1]
        return jnp.clip(q + dq, ch.q_low + margin, ch.q_high - margin)

    # traced once and unrolled: a Python loop traced every iteration again (tracing is most of
    # the environment's compile time on CPU)
    return jax.lax.fori_loop(0, cfg.ik_iterations, iteration, q0, unroll=True)


# ----------------------------------------------------------------------------- geometry
def yaw_of(R: jax.Array) -> jax.Array:
    return jnp.arctan2(R[1, 0], R[0, 0])


def keypoints(pos: jax.Array, R: jax.Array, half: jax.Array) -> jax.Array:
    """The 8 OBB corners and the centre, world frame [9, 3]."""
    return pos + (jnp.asarray(CORNERS) * half) @ R.T


def plate_pose(qpos: jax.Array, lay: Layout) -> tuple[jax.Array, jax.Array]:
    q = qpos[lay.plate_q]
    return q[:2] + jnp.asarray(PLATE_BASE), q[2]


def _clip_norm(v: jax.Array, n: float | jax.Array) -> jax.Array:
    return v * jnp.minimum(1.0, n / (jnp.linalg.norm(v) + 1e-12))


# ----------------------------------------------------------------------------- actions
def learned_mover_action(cfg: EnvConfig, a_mover: jax.Array) -> jax.Array:
    """A learned mover's action as the velocity action `controls` takes (EnvConfig.mover_action):
    with "heading" its `[x, y]` is a direction, scaled to the speed bound (zero stays zero)."""
    a_mover = jnp.clip(jnp.nan_to_num(a_mover), -1.0, 1.0)
    if cfg.mover_action == "velocity":
        return a_mover
    d = a_mover[..., :2]
    d = d / (jnp.linalg.norm(d, axis=-1, keepdims=True) + 1e-6)
    return jnp.concatenate([d, a_mover[..., 2:]], axis=-1)


def residual_mover_action(cfg: EnvConfig, scripted: jax.Array, learned: jax.Array) -> jax.Array:
    """`env.mover_base = "scripted"`: the scripted pattern's action bent by `mover_residual` × the
    learned mover's (both from `learned_mover_action` / `movers.act`), clipped to the speed bound.
    `"steer"`: the sum gives the plate's direction only, at the pattern's own speed."""
    a = scripted + cfg.mover_residual * learned
    if cfg.mover_base == "steer":
        # the clipped sum is slower than the pattern whenever the bend opposes it: session 48's
        # residual movers ran the plates at 0.90 of the bound (docs/results/cpu_s49)
        xy = jnp.linalg.norm(scripted[..., :2]) * movers._safe_unit(a[..., :2])
    else:
        xy = _clip_norm(a[..., :2], 1.0)
    return jnp.concatenate([xy, jnp.clip(a[..., 2:], -1.0, 1.0)], axis=-1)


def controls(st: Statics, g: Game, a_robot: jax.Array, a_mover: jax.Array) -> tuple[Game, jax.Array]:
    """Turns both agents' actions into actuator controls (and the new commanded pose).

    Robot `[x, y, z, θ, g]` in [-1, 1]: a velocity command in the object's yaw frame, scaled to
    0.15 m/s and 0.75 rad/s, integrated into a commanded TCP pose clipped to the robot area and
    kept within `cmd_leash` of the real TCP; IK turns it into joint-position targets.
    `g > 0` opens the gripper, otherwise it closes; with `auto_lift`, a close command holds for
    `grasp_settle_steps`, and a gripper that has been closing that long and held the object
    between both pads at the last substep stays closed and lifts (the grasp primitive: the
    physics still decides whether the object comes along). Mover `[x, y, θ]` in [-1, 1]: the
    plate's velocity over the episode's speed bound, clipped so the plate stays in the mover area.
    """
    cfg, lay = st.cfg, st.layout
    dt = cfg.control_dt
    a_robot = jnp.clip(jnp.nan_to_num(a_robot), -1.0, 1.0)
    a_mover = jnp.clip(jnp.nan_to_num(a_mover), -1.0, 1.0)
    R_obj = quat_to_mat(g.qpos[lay.obj_quat])
    tcp, _, _ = fk_jac(st.chain, g.qpos[lay.arm_q])
    d_obj = _clip_norm(a_robot[:3], 1.0) * cfg.robot_speed * dt
    d_world = rot_z(yaw_of(R_obj)) @ d_obj
    # lifting only once the gripper has been closing for grasp_settle_steps: earlier, a heavy
    # object (the 0.9 kg drill) slips out of fingers that are still closing
    holding = cfg.auto_lift & g.contact_last[0] & g.contact_last[1] & (g.closed_for >= cfg.grasp_settle_steps)
    d_world = jnp.where(holding, jnp.array([0.0, 0.0, cfg.robot_speed * dt]), d_world)
    cmd = jnp.clip(g.cmd_pos + d_world, jnp.asarray(cfg.robot_area_low), jnp.asarray(cfg.robot_area_high))
    cmd = tcp + _clip_norm(cmd - tcp, cfg.cmd_leash)
    yaw = jnp.clip(g.cmd_yaw + a_robot[3] * cfg.robot_yaw_rate * dt, -cfg.jaw_yaw_limit, cfg.jaw_yaw_limit)
    q = ik(st, g.q_ik, cmd, yaw)
    # a close command commits to grasp_settle_steps of closing (the primitive "closes, then
    # lifts"): a policy exploring g then tries whole grasps rather than flickering fingers
    committed = cfg.auto_lift & (g.closed_for > 0) & (g.closed_for < cfg.grasp_settle_steps)
    grip = jnp.where(holding | committed, 0.0, (a_robot[4] > 0).astype(jnp.float32))
    closed_for = jnp.where(grip < 0.5, g.closed_for + 1, 0)
    finger = jnp.where(grip > 0, OPEN, CLOSED)

    xy, _ = plate_pose(g.qpos, lay)
    v_max = g.ratio * cfg.robot_speed
    v = _clip_norm(a_mover[:2], 1.0) * v_max
    lo, hi = jnp.asarray(cfg.mover_area_low), jnp.asarray(cfg.mover_area_high)
    v = (jnp.clip(xy + v * dt, lo, hi) - xy) / dt
    w = a_mover[2] * g.ratio * cfg.mover_yaw_rate
    ctrl = jnp.concatenate([q, jnp.array([finger, finger]), v, w[None]])
    return g.replace(cmd_pos=cmd, cmd_yaw=yaw, q_ik=q, grip=grip, closed_for=closed_for), ctrl


def velocity_towards(st: Statics, g: Game, target: jax.Array, yaw_target: jax.Array) -> jax.Array:
    """The velocity action `[x, y, z, θ]` that moves the commanded TCP pose towards a world
    target at the speed limits (the arm controller of the oracle and of `target` actions)."""
    cfg = st.cfg
    dt = cfg.control_dt
    yaw_o = yaw_of(quat_to_mat(g.qpos[st.layout.obj_quat]))
    a_xyz = rot_z(-yaw_o) @ ((target - g.cmd_pos) / (cfg.robot_speed * dt))
    a_xyz = a_xyz * jnp.minimum(1.0, 1.0 / (jnp.linalg.norm(a_xyz) + 1e-9))
    # the jaw is symmetric under a half turn: go to the nearer of yaw_target and yaw_target + pi
    d_yaw = jnp.mod(yaw_target - g.cmd_yaw + jnp.pi / 2, jnp.pi) - jnp.pi / 2
    a_yaw = jnp.clip(d_yaw / (cfg.robot_yaw_rate * dt), -1.0, 1.0)
    return jnp.concatenate([a_xyz, a_yaw[None]])


def target_action(st: Statics, g: Game, a: jax.Array) -> jax.Array:
    """A learned robot's `target` action (relative goal, see EnvConfig.robot_action) as the
    velocity action the environment executes."""
    cfg, lay = st.cfg, st.layout
    a = jnp.clip(jnp.nan_to_num(a), -1.0, 1.0)
    R_o = quat_to_mat(g.qpos[lay.obj_quat])
    yaw_o = yaw_of(R_o)
    opos = g.qpos[lay.obj_pos]
    top = jnp.max(keypoints(opos, R_o, st.half[g.obj_id])[:, 2])
    lo, hi = cfg.target_z
    xy = rot_z(yaw_o)[:2, :2] @ (a[:2] * cfg.target_xy)
    z = top + lo + (a[2] + 1.0) / 2.0 * (hi - lo)
    target = jnp.concatenate([opos[:2] + xy, z[None]])
    jaw_yaw = yaw_o + cfg.target_yaw_offset + a[3] * cfg.target_yaw
    return jnp.concatenate([velocity_towards(st, g, target, jaw_yaw), a[4:5]])


# ----------------------------------------------------------------------------- observations
def observe(st: Statics, qpos: jax.Array, obj_id: jax.Array) -> tuple[jax.Array, jax.Array, dict]:
    lay = st.layout
    tcp, R_t, _ = fk_jac(st.chain, qpos[lay.arm_q])
    opos = qpos[lay.obj_pos]
    R_o = quat_to_mat(qpos[lay.obj_quat])
    half = st.half[obj_id]
    kp = keypoints(opos, R_o, half)
    rot6 = lambda R: R[:, :2].T.reshape(-1)
    obs_r = jnp.concatenate([tcp, rot6(R_t), ((kp - tcp) @ R_t).reshape(-1),
                             jnp.sum(qpos[lay.finger_q])[None]])
    xy, yaw = plate_pose(qpos, lay)
    P = jnp.array([xy[0], xy[1], lay.plate_top])
    R_p = rot_z(yaw)
    obs_m = jnp.concatenate([(tcp - P) @ R_p, rot6(R_p.T @ R_t), ((kp - P) @ R_p).reshape(-1),
                             jnp.array([xy[0], xy[1], jnp.cos(yaw), jnp.sin(yaw)])])
    geo = dict(tcp=tcp, opos=opos, R_o=R_o, half=half, kp=kp,
               part_pos=st.part_pos[obj_id], part_half=st.part_half[obj_id])
    return obs_r, obs_m, geo


# ----------------------------------------------------------------------------- rewards
def rewards(cfg: EnvConfig, geo: dict, z0: jax.Array, closed_for: jax.Array, c_any: jax.Array,
            c_last: jax.Array, plate_top: float, slide: jax.Array | float = 0.0) -> dict:
    """OGAR / vanilla robot reward, the mover's reward, and the termination events. `slide`: the
    object's horizontal speed relative to the plate's surface under it (`slide_speed`)."""
    tcp, opos = geo["tcp"], geo["opos"]
    top = jnp.max(geo["kp"][:, 2])
    d12 = jnp.sqrt((tcp[0] - opos[0]) ** 2 + (tcp[1] - opos[1]) ** 2 + (tcp[2] - top) ** 2)
    local = (tcp - opos) @ geo["R_o"]
    if cfg.r_box_region == "parts":
        in_box = jnp.any(jnp.all(jnp.abs(local - geo["part_pos"]) <= geo["part_half"], axis=-1))
    else:
        in_box = jnp.all(jnp.abs(local) <= geo["half"])
    pads = c_last[0] & c_last[1]
    closed = closed_for > 0
    grasping = pads & closed
    success = grasping & (opos[2] - z0 >= cfg.lift_height)
    fell = (opos[2] < plate_top - 0.01) & ~success  # never both: a success wins
    # pads alone touching a gripper in its closing window is a grasp under way (one pad meets the
    # object first), not a collision: penalising it taught OGAR robots never to close on the short
    # objects. A gripper closed for longer (pushing with its fingers) collides as any link does.
    links = jnp.any(c_any[2:])  # the hand or an arm link, anything but the two pads
    closing = closed & (closed_for <= cfg.grasp_settle_steps) & ~links
    collided = jnp.any(c_any) & ~grasping & ~closing
    p_dis = -cfg.w_dis * d12
    if cfg.reward == "ogar":
        paid = in_box
        if cfg.r_box_mode == "open_or_holding":  # closed on nothing past the closing window: no R_b
            paid = paid & ~(closed & ~grasping & (closed_for > cfg.grasp_settle_steps))
        shaped = jnp.where(paid, cfg.r_box, p_dis) + cfg.p_time
        if cfg.collision_check:
            charged = collided
            if cfg.collision_rule == "open_pads":  # an open jaw's pads may touch while it explores
                charged = charged & (closed | links)
            elif cfg.collision_rule == "gentle_pads":  # ... but not shove the object along the plate
                charged = charged & (closed | links | (slide > cfg.pad_slide_max))
            shaped = shaped + jnp.where(charged, cfg.p_coll, 0.0)
    else:
        shaped = p_dis
    r1 = jnp.where(success, cfg.r_success, jnp.where(fell, cfg.p_out, shaped))
    if cfg.mover_reward == "grasparl":
        r2 = -p_dis + jnp.where(d12 < cfg.d_safe, -cfg.d_safe, 0.0)
        r2 = r2 + jnp.where(success, cfg.mover_r_success, 0.0)
        r2 = r2 + jnp.where(fell, cfg.mover_r_fell, 0.0)
    else:
        r2 = -r1
    return dict(r1=r1, r2=r2, success=success, fell=fell, collided=collided,
                in_box=in_box, d12=d12)


def slide_speed(lay: Layout, qpos: jax.Array, qvel: jax.Array) -> jax.Array:
    """The object's horizontal speed relative to the plate's surface point under it (the plate's
    x / y slide velocity plus its yaw rate crossed with the object's offset from the plate's
    centre): about zero while the object rides the plate, large while something shoves it."""
    xy, _ = plate_pose(qpos, lay)
    v = qvel[lay.plate_v]
    r = qpos[lay.obj_pos][:2] - xy
    surface = v[:2] + v[2] * jnp.array([-r[1], r[0]])
    return jnp.linalg.norm(qvel[lay.obj_v][:2] - surface)


def advance(st: Statics, g: Game, qpos: jax.Array, qvel: jax.Array, c_any: jax.Array,
            c_last: jax.Array) -> Game:
    """After physics: observations, rewards, termination; t + 1.

    A diverged simulation (non-finite or absurd velocities: rare, but 4096 environments × 10
    substeps make rare events certain) truncates its episode with zero rewards and the last
    finite state, so one environment cannot poison the batch's update; `diverged` counts it."""
    ok = jnp.all(jnp.isfinite(qpos)) & jnp.all(jnp.isfinite(qvel)) & (jnp.max(jnp.abs(qvel)) < MAX_QVEL)
    qpos, qvel = jnp.where(ok, qpos, g.qpos), jnp.where(ok, qvel, 0.0)
    obs_r, obs_m, geo = observe(st, qpos, g.obj_id)
    r = rewards(st.cfg, geo, g.obj_z0, g.closed_for, c_any, c_last, st.layout.plate_top,
                slide_speed(st.layout, qpos, qvel))
    t = g.t + 1
    success = r["success"] & ok
    terminated = success | (r["fell"] & ok)
    zero = jnp.zeros((), jnp.float32)
    return g.replace(
        qpos=qpos, qvel=qvel, contact_any=c_any, contact_last=c_last, t=t,
        obs_robot=obs_r, obs_mover=obs_m, reward_robot=jnp.where(ok, r["r1"], zero),
        reward_mover=jnp.where(ok, r["r2"], zero), terminated=terminated,
        truncated=((t >= st.cfg.max_steps) | ~ok) & ~terminated,
        success=success, fell=r["fell"] & ok, collided=r["collided"], in_box=r["in_box"], d12=r["d12"],
        diverged=~ok)


# ----------------------------------------------------------------------------- reset
def reset(st: Statics, key: jax.Array, cell: Cell, n_objects: jax.Array,
          allowed_patterns: jax.Array, traj: movers.Trajectories) -> Game:
    """A new episode for one slot: object, speed ratio, pattern and its parameters, poses."""
    cfg, lay = st.cfg, st.layout
    key, k_obj, k_ratio, k_pat, k_mov, k_yaw = jax.random.split(key, 6)
    obj = jnp.where(cell.obj >= 0, cell.obj, jax.random.randint(k_obj, (), 0, n_objects))
    lo, hi = cell.ratio_lo, cell.ratio_hi
    # uniform on (lo, hi]: 1 - U[0,1) lies in (0, 1]
    ratio = lo + (hi - lo) * (1.0 - jax.random.uniform(k_ratio))
    ratio = jnp.where(hi <= lo, hi, ratio)
    pat = jnp.where(cell.pattern >= 0, cell.pattern,
                    allowed_patterns[jax.random.randint(k_pat, (), 0, allowed_patterns.shape[0])])
    mst, xy, yaw = movers.init(k_mov, pat, ratio, cfg, traj, cell.traj)
    half = st.half[obj]
    z0 = lay.plate_top + half[2]
    oyaw = yaw + jax.random.uniform(k_yaw, (), minval=-jnp.pi, maxval=jnp.pi)
    qpos = jnp.zeros(lay.nq)
    qpos = qpos.at[lay.arm_q].set(st.q_home).at[lay.finger_q].set(OPEN)
    qpos = qpos.at[lay.plate_q].set(jnp.array([xy[0] - PLATE_BASE[0], xy[1] - PLATE_BASE[1], yaw]))
    qpos = qpos.at[lay.obj_pos].set(jnp.array([xy[0], xy[1], z0 + 0.0005]))
    qpos = qpos.at[lay.obj_quat].set(jnp.array([jnp.cos(oyaw / 2), 0.0, 0.0, jnp.sin(oyaw / 2)]))
    obs_r, obs_m, geo = observe(st, qpos, obj)
    f = jnp.asarray(False)
    z = jnp.zeros((), jnp.float32)  # strongly typed, as after a step (no recompilation)
    return Game(
        qpos=qpos, qvel=jnp.zeros(lay.nv), contact_any=jnp.zeros(len(CONTACT_SENSORS), bool),
        contact_last=jnp.zeros(len(CONTACT_SENSORS), bool),
        obj_id=obj, ratio=ratio, t=jnp.asarray(0, jnp.int32), cmd_pos=geo["tcp"], cmd_yaw=z,
        q_ik=st.q_home, grip=jnp.ones((), jnp.float32), closed_for=jnp.asarray(0, jnp.int32), obj_z0=z0,
        mover=mst, cell=cell, key=key,
        obs_robot=obs_r, obs_mover=obs_m, reward_robot=z, reward_mover=z, terminated=f, truncated=f,
        success=f, fell=f, collided=f, in_box=f, d12=z, diverged=f)
