"""The one Python object the Rust orchestrator drives: the batched game on the device.

Rust owns the loop, the controllers and the bookkeeping; it calls these methods with plain
numbers and lists and gets plain lists (or JSON strings for records) back, once per step.

    b = Backend('{"backend": "auto"}')
    rows = b.reset(seed, objects, patterns, ratio_lo, ratio_hi)     # one observation row per slot
    rows, done, success, length, fell, collided = b.step(actions)   # actions: [[x, y, z, θ, g], ...]

Observation rows for the classical baselines are the ground-truth state of SPEC's state mode:
`[step, tcp x y z, tcp yaw, jaw, obj x y z, obj yaw, obj id, obj z0, q1..q7]` (world frame,
arm joint angles last).
"""

from __future__ import annotations

import json
from typing import Any, Sequence

import jax
import jax.numpy as jnp
import numpy as np

from . import game, objects
from .commands import resolve_backend
from .config import EnvConfig, PATTERNS, TEST_PATTERNS
from .env import Env, State
from .scene import Layout, quat_to_mat

BACKEND_KEYS = {"backend", "env", "trajectories", "nthread"}


def _rows(g: game.Game) -> jax.Array:
    R_t = jnp.stack([g.obs_robot[:, 3:6], g.obs_robot[:, 6:9]], -1)  # rot6 = R[:, :2]^T flattened
    tcp_yaw = jnp.arctan2(R_t[:, 1, 0], R_t[:, 0, 0])
    R_o = jax.vmap(quat_to_mat)(g.qpos[:, Layout.obj_quat])
    obj_yaw = jnp.arctan2(R_o[:, 1, 0], R_o[:, 0, 0])
    return jnp.concatenate([
        g.t[:, None].astype(jnp.float32), g.obs_robot[:, :3], tcp_yaw[:, None], g.obs_robot[:, 36:37],
        g.qpos[:, Layout.obj_pos], obj_yaw[:, None], g.obj_id[:, None].astype(jnp.float32), g.obj_z0[:, None],
        g.qpos[:, Layout.arm_q],
    ], 1)


class Backend:
    def __init__(self, config_json: str = "{}"):
        cfg: dict[str, Any] = json.loads(config_json or "{}")
        unknown = sorted(set(cfg) - BACKEND_KEYS)
        if unknown:
            raise ValueError(f"unknown backend setting(s): {', '.join(unknown)}")
        self.cfg = EnvConfig.from_dict(cfg.get("env"))
        trajs = list(cfg.get("trajectories", ()))
        self.backend = resolve_backend(cfg.get("backend", "auto"))
        self.env = Env(self.cfg, backend=self.backend, patterns=TEST_PATTERNS, trajectories=trajs,
                       nthread=cfg.get("nthread"))
        self.state: State | None = None
        self._rows = jax.jit(_rows)

    # --------------------------------------------------------------- what Rust asks once
    def info(self) -> str:
        t = self.env.tables
        c = self.cfg
        return json.dumps({
            "backend": self.backend,
            "device": jax.devices()[0].device_kind,
            "objects": list(objects.NAMES),
            "patterns": list(PATTERNS),
            "max_steps": c.max_steps,
            "limits": {"control_dt": c.control_dt, "robot_speed": c.robot_speed,
                       "robot_yaw_rate": c.robot_yaw_rate, "area_low": list(c.robot_area_low),
                       "area_high": list(c.robot_area_high),
                       "jaw_yaw_limit": c.jaw_yaw_limit},
            "shapes": [_shapes(o) for o in objects.OBJECTS],
            "grasps": [{"pos": [float(x) for x in t.grasp_pos[k]], "yaw": float(t.grasp_yaw[k]),
                        "width": float(t.grasp_width[k])} for k in range(len(objects.NAMES))],
        })

    # --------------------------------------------------------------- per episode / step
    def reset(self, seed: int, objects_: Sequence[int], patterns: Sequence[int],
              ratio_lo: Sequence[float], ratio_hi: Sequence[float]) -> list[list[float]]:
        n = len(objects_)
        if not (len(patterns) == len(ratio_lo) == len(ratio_hi) == n) or n == 0:
            raise ValueError("reset needs one object, pattern and speed interval per slot")
        cells = self.env.cells(n, obj=list(objects_), pattern=list(patterns), ratio=(ratio_lo, ratio_hi))
        self.state = self.env.reset(jax.random.key(seed), cells=cells)
        return np.asarray(self._rows(self.state.game), np.float64).tolist()

    def step(self, actions: Sequence[Sequence[float]]):
        if self.state is None:
            raise RuntimeError("step before reset")
        a = jnp.asarray(np.asarray(actions, np.float32).reshape(-1, 5))
        s = self.env.step(self.state, a)
        self.state = s
        g = s.game
        return (np.asarray(self._rows(g), np.float64).tolist(), np.asarray(g.done).tolist(),
                np.asarray(g.success).tolist(), np.asarray(s.final_t).tolist(),
                np.asarray(g.fell).tolist(), np.asarray(g.collided).tolist())


def _shapes(o: objects.YcbObject) -> list[dict[str, Any]]:
    """The object's collision primitives in its frame (for grasp generation)."""
    out = [{"kind": "box", "pos": list(map(float, b.pos)), "half": list(map(float, b.size))} for b in o.boxes]
    if o.capsule is not None:
        r, hz = o.capsule.size
        out.append({"kind": "capsule", "pos": list(map(float, o.capsule.pos)), "half": [float(r), float(r), float(hz + r)]})
    return out

