"""The physics scene: loading the MJCF, named indices, and the Panda's kinematics in JAX.

The kinematic chain (joint axes, body offsets, tool centre point) is read from the compiled
MjModel, so the JAX forward kinematics used by the IK agrees with the simulator by construction
(tested against MuJoCo's own site positions).
"""

from __future__ import annotations

import dataclasses
import functools
import pathlib
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

SCENE_XML = pathlib.Path(__file__).parent / "assets" / "scene.xml"

ARM_BODIES = ("link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand")
# Home posture: the tool centre point above the middle of the mover area, pointing down.
Q_HOME = np.array([0.0, 0.25, 0.0, -2.3, 0.0, 2.55, np.pi / 4])
PLATE_BASE = np.array([0.4, 0.0])            # plate joint origin in the world (x, y)
# robot-object contact sensors, finger pads first (a grasp is both pads in contact)
CONTACT_SENSORS = ("c_lf_pad", "c_rf_pad", "c_hand", "c_link7", "c_link6", "c_link5")


class Layout:
    """Indices into qpos/qvel/ctrl, fixed by the MJCF (checked against the model in `layout`)."""
    arm_q = slice(0, 7)
    finger_q = slice(7, 9)
    plate_q = slice(9, 12)
    obj_pos = slice(12, 15)
    obj_quat = slice(15, 19)
    plate_v = slice(9, 12)
    obj_v = slice(12, 15)             # the free joint's linear velocity (world frame)
    arm_u = slice(0, 7)
    finger_u = slice(7, 9)
    plate_u = slice(9, 12)
    plate_top = 0.02
    plate_half = 0.12

    def __init__(self, nq: int, nv: int, nu: int):
        self.nq, self.nv, self.nu = nq, nv, nu


@functools.lru_cache(maxsize=None)
def load_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE_XML))


def layout(model: mujoco.MjModel) -> Layout:
    lay = Layout(nq=model.nq, nv=model.nv, nu=model.nu)
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SENSOR, i) for i in range(model.nsensor)]
    assert tuple(names) == CONTACT_SENSORS, names
    assert model.jnt(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "object")).qposadr[0] == 12
    plate = model.geom("plate")
    assert np.isclose(plate.pos[2] + plate.size[2], lay.plate_top)
    return lay


@dataclasses.dataclass(frozen=True)
class Chain:
    """Serial chain link1..hand: fixed offsets, then a rotation about local z by each joint."""
    pos: np.ndarray      # [8, 3]
    quat: np.ndarray     # [8, 4]
    tcp: np.ndarray      # [3] tool centre point in the hand frame
    q_low: np.ndarray    # [7]
    q_high: np.ndarray   # [7]


def chain(model: mujoco.MjModel) -> Chain:
    ids = [model.body(n).id for n in ARM_BODIES]
    for k, b in enumerate(ids[:7]):
        j = model.body_jntadr[b]
        assert np.allclose(model.jnt_axis[j], [0, 0, 1]) and np.allclose(model.jnt_pos[j], 0), k
    rng = model.jnt_range[[model.body_jntadr[b] for b in ids[:7]]]
    return Chain(pos=model.body_pos[ids].copy(), quat=model.body_quat[ids].copy(),
                 tcp=model.site("tcp").pos.copy(), q_low=rng[:, 0].copy(), q_high=rng[:, 1].copy())


def quat_to_mat(q: jax.Array, xp: Any = jnp) -> jax.Array:
    """Rotation matrices of quaternions [..., 4] (w, x, y, z); `xp=np` for numpy constants."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    n = xp.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return xp.stack([
        xp.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        xp.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        xp.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def rot_z(a: jax.Array) -> jax.Array:
    c, s = jnp.cos(a), jnp.sin(a)
    z, o = jnp.zeros_like(a), jnp.ones_like(a)
    return jnp.stack([jnp.stack([c, -s, z], -1), jnp.stack([s, c, z], -1),
                      jnp.stack([z, z, o], -1)], -2)


def _turn_z(R: Any, a: jax.Array) -> jax.Array:
    """R @ rot_z(a), as two columns' rotation."""
    c, s = jnp.cos(a), jnp.sin(a)
    return jnp.stack([R[:, 0] * c + R[:, 1] * s, R[:, 1] * c - R[:, 0] * s, R[:, 2]], 1)


def chain_frames(ch: Chain, q: jax.Array) -> tuple[jax.Array, jax.Array, list, list]:
    """TCP position and rotation for arm joints q [7], with each joint's world axis and origin.
    The chain's fixed transforms are numpy constants, folded before the first joint: tracing
    costs per traced op, and this runs many times in every environment step (IK iterations,
    observations), so the walk keeps to the ops that depend on q."""
    fixed = quat_to_mat(np.asarray(ch.quat, np.float64), np)
    R: Any = np.eye(3)
    p: Any = np.zeros(3)
    axes, origins = [], []
    for k in range(8):  # unrolled at trace time: 8 fixed transforms
        p = p + R @ ch.pos[k]
        R = R @ fixed[k]
        if k < 7:
            axes.append(R[:, 2]); origins.append(p)
            R = _turn_z(R, q[k])
    return p + R @ ch.tcp, R, axes, origins


def fk(ch: Chain, q: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Tool-centre-point position and rotation matrix for arm joints q [7]."""
    tcp, R, _, _ = chain_frames(ch, q)
    return tcp, R
