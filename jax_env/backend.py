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

from . import game, learner, objects, selfplay
from .commands import device_name, resolve_backend
from .config import EnvConfig, PATTERNS, TEST_PATTERNS
from .env import Env, State
from .scene import PLATE_BASE, Layout, quat_to_mat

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
        # one compiled evaluation for every unit of a benchmark (same policy shapes, slot count)
        self._evaluate = jax.jit(
            lambda r, s, k, reading: selfplay.evaluate(self.env, r, s, k, self.cfg.max_steps, reading), static_argnums=3)
        self._templates: dict[str, Any] = {}
        half = jnp.asarray(self.env.statics.half)
        self._poses = jax.jit(lambda g: jnp.concatenate([
            g.qpos[:, Layout.plate_q][:, :2] + jnp.asarray(PLATE_BASE), g.qpos[:, Layout.plate_q][:, 2:3],
            g.qpos[:, Layout.obj_quat], half[g.obj_id]], 1))

    # --------------------------------------------------------------- what Rust asks once
    def info(self) -> str:
        t = self.env.tables
        c = self.cfg
        return json.dumps({
            "backend": self.backend,
            "device": device_name(),
            "objects": list(objects.NAMES),
            "patterns": list(PATTERNS),
            "max_steps": c.max_steps,
            "physics": c.physics,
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

    def _policy(self, learner_json: str, policy: Any) -> Any:
        from .trainer import policy_from_map, policy_template

        if learner_json not in self._templates:
            self._templates[learner_json] = policy_template(learner_json, game.OBS_ROBOT, 5)
        return policy_from_map(self._templates[learner_json], policy)

    def poses(self) -> list[list[float]]:
        """For recordings, per slot: plate x, y (world) and yaw, the object's quaternion (w, x,
        y, z) and half extents."""
        if self.state is None:
            raise RuntimeError("poses before reset")
        return np.asarray(self._poses(self.state.game), np.float64).tolist()

    def policy_trace(self, learner_json: str, policy: Any, seed: int, obj: int, pattern: int,
                     ratio_lo: float, ratio_hi: float, env_json: str = "{}") -> tuple[list[list[float]], bool]:
        """One episode of an RL policy, for a recording: per step the baseline observation row
        followed by `poses()`'s row, from the reset `reset(seed, [obj], ...)` gives; and whether
        it succeeded. (The step that ends the episode shows the next episode's reset state, so
        it is not in the trace.)"""
        robot = self._policy(learner_json, policy)
        reading = self._reading(env_json)
        rows = self.reset(seed, [obj], [pattern], [ratio_lo], [ratio_hi])
        trace = [rows[0] + self.poses()[0]]
        carry = learner.init_carry(robot.cfg, game.OBS_ROBOT, 1)
        done = jnp.ones(1, bool)
        act, _ = selfplay.stepwise_eval_fns(self.env, reading)  # the evaluation's own policy step
        key = jax.random.fold_in(jax.random.key(seed), 7)
        for k in jax.random.split(key, self.cfg.max_steps):
            carry, a = act(robot, carry, self.state.game, done, k)
            self.state = self.env.step(self.state, a)
            done = self.state.game.done
            if bool(done[0]):
                return trace, bool(self.state.game.success[0])
            trace.append(np.asarray(self._rows(self.state.game), np.float64)[0].tolist() + self.poses()[0])
        return trace, False

    def _reading(self, env_json: str) -> EnvConfig | None:
        reading = self.cfg.with_action_reading(json.loads(env_json or "{}"))
        return None if reading == self.cfg else reading

    def evaluate_policy(self, learner_json: str, policy: Any, seed: int, objects_: Sequence[int],
                        patterns: Sequence[int], ratio_lo: Sequence[float], ratio_hi: Sequence[float],
                        env_json: str = "{}") -> str:
        """The first episode of each slot with an RL robot policy (deterministic), from the same
        reset as `reset(seed, ...)` gives the baselines, so every method meets the same
        episodes; its actions read with the action keys of `env_json` (the policy's `env`
        metadata). Returns JSON lists per slot: success, length, collided, fell."""
        n = len(objects_)
        if not (len(patterns) == len(ratio_lo) == len(ratio_hi) == n) or n == 0:
            raise ValueError("evaluate_policy needs one object, pattern and speed interval per slot")
        robot = self._policy(learner_json, policy)
        reading = self._reading(env_json)
        cells = self.env.cells(n, obj=list(objects_), pattern=list(patterns), ratio=(ratio_lo, ratio_hi))
        s = self.env.reset(jax.random.key(seed), cells=cells)
        key = jax.random.fold_in(jax.random.key(seed), 7)
        if self.backend == "mjx":
            r = self._evaluate(robot, s, key, reading)
        else:
            r = selfplay.evaluate(self.env, robot, s, key, self.cfg.max_steps, reading)
        r = jax.device_get(r)
        return json.dumps({k: np.asarray(r[k]).astype(int if k == "length" else bool).tolist()
                           for k in ("success", "length", "collided", "fell")})


def _shapes(o: objects.YcbObject) -> list[dict[str, Any]]:
    """The object's collision primitives in its frame (for grasp generation)."""
    out = [{"kind": "box", "pos": list(map(float, b.pos)), "half": list(map(float, b.size))} for b in o.boxes]
    if o.capsule is not None:
        r, hz = o.capsule.size
        out.append({"kind": "capsule", "pos": list(map(float, o.capsule.pos)), "half": [float(r), float(r), float(hz + r)]})
    return out

