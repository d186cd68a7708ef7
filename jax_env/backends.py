"""Physics backends behind one interface: MJX (JAX, any device) and native MuJoCo (CPU).

A backend advances a batch of environments by one control step (`substeps` physics steps at a
fixed control) and reports qpos, qvel and the robot-object contact sensors (any substep, last
substep). The game logic in `game.py` is shared; only this step differs.

- `MjxBackend`: pure JAX; fused with the game logic into one jitted, vmapped step. Each
  environment's object is selected by swapping the object's geom sizes, poses, mass and
  inertia into the model inside the vmap (MJX model batching), so one compiled program serves
  all six objects.
- `NativeBackend`: `mujoco.rollout` over the batch with a persistent thread pool, one MjModel per
  object. On CPUs it is several times faster than MJX (see docs/BENCHMARKS.md).
"""

from __future__ import annotations

import os
from typing import Any

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from .objects import ObjectTables


class MjxBackend:
    name = "mjx"

    def __init__(self, model: mujoco.MjModel, tables: ObjectTables, substeps: int):
        from mujoco import mjx

        self._mjx = mjx
        # this process's own first device: MJX's default is jax.devices()[0], process 0's in a
        # several-host run
        dev = jax.local_devices()[0]
        self.model = mjx.put_model(model, device=dev)
        self.substeps = substeps
        self.fields = {k: jnp.asarray(v, jnp.float32) for k, v in tables.model.items()}
        self.data0 = mjx.make_data(self.model, device=dev)

    def init_one(self, qpos: jax.Array) -> Any:
        return self.data0.replace(qpos=qpos)

    def step_one(self, d: Any, ctrl: jax.Array, obj_id: jax.Array):
        m = self.model.tree_replace({k: v[obj_id] for k, v in self.fields.items()})
        d = d.replace(ctrl=ctrl)

        def sub(d, _):
            d = self._mjx.step(m, d)
            return d, d.sensordata

        d, sens = jax.lax.scan(sub, d, None, length=self.substeps)
        return d, d.qpos, d.qvel, jnp.any(sens > 0, axis=0), sens[-1] > 0

    def reset_where_one(self, done: jax.Array, d: Any, qpos: jax.Array) -> Any:
        fresh = self.init_one(qpos)
        return jax.tree.map(lambda a, b: jnp.where(done, a, b), fresh, d)


class NativeBackend:
    """CPU physics with MuJoCo's C engine through `mujoco.rollout` (state kept as numpy)."""
    name = "native"

    def __init__(self, models: list[mujoco.MjModel], substeps: int, nthread: int | None = None):
        from mujoco import rollout

        self.nthread = nthread or max(1, len(os.sched_getaffinity(0)))
        self.models = models
        model = models[0]
        # MjData must come from the very model it steps with, so each object has its own
        self.datas = [[mujoco.MjData(m) for _ in range(self.nthread)] for m in models]
        self.spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.nstate = mujoco.mj_stateSize(model, self.spec)
        self.nq, self.nv, self.nu = model.nq, model.nv, model.nu
        self.substeps = substeps
        self.rollout = rollout.Rollout(nthread=self.nthread)
        self.warm = None

    def init(self, qpos: np.ndarray) -> np.ndarray:
        s = np.zeros((qpos.shape[0], self.nstate))
        s[:, 1:1 + self.nq] = qpos
        return s

    def step(self, state: np.ndarray, ctrl: np.ndarray, obj_id: np.ndarray):
        ctrl = np.repeat(np.asarray(ctrl, np.float64)[:, None, :], self.substeps, axis=1)
        obj_id = np.asarray(obj_id)
        last = np.empty_like(state)
        sens = np.empty((state.shape[0], self.substeps, self.models[0].nsensordata))
        for k in np.unique(obj_id):  # one rollout per object present in the batch
            idx = np.nonzero(obj_id == k)[0]
            st_k, sens[idx] = self.rollout.rollout(self.models[k], self.datas[k], state[idx], ctrl[idx],
                                                   nstep=self.substeps)
            last[idx] = st_k[:, -1]
        qpos = last[:, 1:1 + self.nq]
        qvel = last[:, 1 + self.nq:1 + self.nq + self.nv]
        return last, qpos, qvel, np.any(sens > 0, axis=1), sens[:, -1] > 0

    def reset_where(self, done: np.ndarray, state: np.ndarray, qpos: np.ndarray) -> np.ndarray:
        return np.where(np.asarray(done)[:, None], self.init(np.asarray(qpos)), state)
