"""A scripted oracle grasp from ground truth: the check that the physics allows the task.

Approach above the object's predefined grasp (objects.py) aligned in yaw, descend, close, lift,
leading the plate's motion by its measured velocity. It acts through the same action interface
and velocity limits as the learned robot, so its success proves the task is feasible for them.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct

from . import game
from .scene import quat_to_mat

APPROACH_HEIGHT = 0.08
LIFT = 0.12
CLOSE_STEPS = 8


@struct.dataclass
class OracleState:
    phase: jax.Array   # 0 above, 1 descend, 2 close, 3 lift
    timer: jax.Array

    @staticmethod
    def init(batch: int) -> "OracleState":
        return OracleState(phase=jnp.zeros(batch, jnp.int32), timer=jnp.zeros(batch, jnp.int32))


def _wrap(a):
    return jnp.mod(a + jnp.pi, 2 * jnp.pi) - jnp.pi


def act_one(st: game.Statics, grasp_pos: jax.Array, grasp_yaw: jax.Array, g: game.Game,
            o: OracleState) -> tuple[OracleState, jax.Array]:
    cfg, lay = st.cfg, st.layout
    dt = cfg.control_dt
    o = jax.tree.map(lambda x: jnp.where(g.t == 0, jnp.zeros_like(x), x), o)  # new episode
    R_o = quat_to_mat(g.qpos[lay.obj_quat])
    yaw_o = game.yaw_of(R_o)
    gp = g.qpos[lay.obj_pos] + R_o @ grasp_pos[g.obj_id]
    lead = jnp.concatenate([g.qvel[lay.plate_v][:2] * 2 * dt, jnp.zeros(1)])
    yaw_t = yaw_o + grasp_yaw[g.obj_id]
    yaw_t = g.cmd_yaw + _wrap(2 * (yaw_t - g.cmd_yaw)) / 2  # the jaw is symmetric under +pi
    tcp, _, _ = game.fk_jac(st.chain, g.qpos[lay.arm_q])
    above = gp + jnp.array([0.0, 0.0, APPROACH_HEIGHT]) + lead
    at = gp + lead
    lifted = jnp.concatenate([at[:2], jnp.maximum(gp[2], g.obj_z0)[None] + LIFT])
    target = jnp.select([o.phase == 0, o.phase == 3], [above, lifted], at)
    lo = jnp.asarray(cfg.robot_area_low)
    err = tcp - jnp.maximum(target, lo)
    yaw_ok = jnp.abs(_wrap(yaw_t - g.cmd_yaw)) < 0.05
    nxt = jnp.select(
        [(o.phase == 0) & (jnp.linalg.norm(err[:2]) < 0.01) & (jnp.abs(err[2]) < 0.02) & yaw_ok,
         (o.phase == 1) & (jnp.linalg.norm(err) < 0.006),
         (o.phase == 2) & (o.timer >= CLOSE_STEPS)],
        [1, 2, 3], o.phase)
    timer = jnp.where(o.phase == 2, o.timer + 1, 0)
    a_g = jnp.where(o.phase >= 2, -1.0, 1.0)
    return OracleState(phase=nxt, timer=timer), jnp.concatenate([game.velocity_towards(st, g, target, yaw_t), a_g[None]])


def act(st: game.Statics, grasp_pos, grasp_yaw, gm: game.Game, o: OracleState):
    return jax.vmap(lambda g, s: act_one(st, grasp_pos, grasp_yaw, g, s))(gm, o)


def run_episodes(env, key: jax.Array, cells: game.Cell) -> dict[str, "np.ndarray"]:
    """One oracle episode per slot of `cells`; returns per-slot success, length and fall-off.

    Each slot's first episode is recorded; slots that finish early keep stepping (auto-reset)
    until every slot has finished once, at most `max_steps` control steps.
    """
    import numpy as np

    tabs = env.tables
    gpos, gyaw = jnp.asarray(tabs.grasp_pos, jnp.float32), jnp.asarray(tabs.grasp_yaw, jnp.float32)
    act_j = jax.jit(lambda gm, o: act(env.statics, gpos, gyaw, gm, o))
    s = env.reset(key, cells=cells)
    batch = cells.obj.shape[0]
    o = OracleState.init(batch)
    finished = np.zeros(batch, bool)
    success = np.zeros(batch, bool)
    fell = np.zeros(batch, bool)
    length = np.zeros(batch, np.int32)
    for _ in range(env.cfg.max_steps):
        o, a = act_j(s.game, o)
        s = env.step(s, a)
        done = np.asarray(s.game.terminated | s.game.truncated)
        new = done & ~finished
        success[new] = np.asarray(s.game.success)[new]
        fell[new] = np.asarray(s.game.fell)[new]
        length[new] = np.asarray(s.final_t)[new]
        finished |= done
        if finished.all():
            break
    length[~finished] = env.cfg.max_steps
    return {"success": success, "length": length, "fell": fell, "obj": np.asarray(cells.obj)}
