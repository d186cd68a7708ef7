"""The batched move-and-grasp environment: `reset(key, ...) -> State`, `step(State, a_robot,
a_mover) -> State`, jit-compiled and vmapped, with auto-reset of finished episodes.

    env = Env(EnvConfig(), backend="mjx")
    s = env.reset(jax.random.key(0), batch=1024)
    s = env.step(s, a_robot, a_mover)        # a_mover=None: the scripted movers of each slot

After `step`, `s.game` holds the transition's rewards and done flags together with the
observations *after* auto-reset (as brax and gymnax do): `s.game.obs_robot` of a finished slot is
already the first observation of its next episode; `s.final` keeps the last observation before
the reset for bootstrapping.
"""

from __future__ import annotations

import copy
from typing import Any, Sequence

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from flax import struct

from . import game, movers, objects, scene
from .config import PATTERNS, TRAIN_PATTERNS, EnvConfig
from .cpu import configure_cpu

configure_cpu()


@struct.dataclass
class State:
    game: game.Game          # batched [B, ...]
    phys: Any                # backend physics state, batched
    final_obs_robot: jax.Array
    final_obs_mover: jax.Array
    final_t: jax.Array       # episode length at the last step (meaningful where done)


HOME_IK_ITERATIONS = 60


def home_posture(ch: scene.Chain, cfg: EnvConfig) -> np.ndarray:
    """Joint angles that put the TCP at `cfg.home_tcp`, pointing down (IK from the nominal pose).
    One IK iteration is jitted and applied 60 times: run op by op, the 60 iterations took 10 s
    of every environment's construction on 2 CPU cores (every CLI command and test paid it)."""
    st = game.Statics(half=jnp.zeros((1, 3)), q_home=jnp.asarray(scene.Q_HOME), part_pos=jnp.zeros((1, 3, 3)),
                      part_half=-jnp.ones((1, 3, 3)), chain=ch, layout=None,
                      cfg=cfg.__class__(**{**cfg.__dict__, "ik_iterations": 1}))
    one = jax.jit(lambda q: game.ik(st, q, jnp.asarray(cfg.home_tcp), jnp.asarray(0.0)))
    q = jnp.asarray(scene.Q_HOME)
    for _ in range(HOME_IK_ITERATIONS):
        q = one(q)
    return np.asarray(q)


class Env:
    def __init__(self, cfg: EnvConfig | None = None, backend: str = "mjx",
                 objects_: Sequence[str] | str = "all", patterns: Sequence[str] = TRAIN_PATTERNS,
                 trajectories: Sequence[str] = (), nthread: int | None = None):
        self.cfg = cfg or EnvConfig()
        # a copy: the settings below are this Env's, never the cached scene's (nor another Env's)
        self.model = copy.deepcopy(scene.load_model())
        self.layout = scene.layout(self.model)
        self.chain = scene.chain(self.model)
        self.object_models = objects.compile_object_models(scene.SCENE_XML)
        self.tables = objects.build_tables(self.object_models)
        # the physics timestep, solver and contact cap follow the config (control_dt / substeps,
        # solver and line-search iterations, max_contacts), not the MJCF's defaults; every model
        # gets all of them, so the object models differ from the template only in the object
        cap = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_NUMERIC, "max_contact_points")
        for m in [self.model, *self.object_models]:
            m.opt.timestep = self.cfg.physics_dt
            m.opt.iterations = self.cfg.solver_iterations
            m.opt.ls_iterations = self.cfg.ls_iterations
            m.numeric_data[m.numeric_adr[cap]] = self.cfg.max_contacts or -1  # MJX reads it, MuJoCo not
        self.object_ids = jnp.asarray(objects.object_ids(objects_), jnp.int32)
        unknown = [p for p in patterns if p not in PATTERNS]
        if unknown:
            raise ValueError(f"unknown pattern(s) {unknown}; choose from {', '.join(PATTERNS)}")
        self.patterns = jnp.asarray([movers.PATTERN_ID[p] for p in patterns], jnp.int32)
        self.traj = movers.stack_trajectories([movers.load_trajectory(p, self.cfg) for p in trajectories])
        self.statics = game.Statics(half=jnp.asarray(self.tables.half, jnp.float32),
                                    q_home=jnp.asarray(home_posture(self.chain, self.cfg), jnp.float32),
                                    part_pos=jnp.asarray(self.tables.part_pos, jnp.float32),
                                    part_half=jnp.asarray(self.tables.part_half, jnp.float32),
                                    chain=self.chain, layout=self.layout, cfg=self.cfg)
        if backend == "mjx":
            self.backend = backends_mjx(self.model, self.tables, self.cfg.substeps)
        elif backend == "native":
            from .backends import NativeBackend
            self.backend = NativeBackend(self.object_models, self.cfg.substeps, nthread)
        else:
            raise ValueError(f"unknown backend {backend!r}; choose 'mjx' or 'native'")
        self._reset_j = jax.jit(self._reset_game)
        if backend == "mjx":
            self._step_j = jax.jit(self._step_mjx, static_argnames=("scripted", "scripted_slots"))
        else:
            self._pre_j = jax.jit(self._pre, static_argnames=("scripted", "scripted_slots"))
            self._post_j = jax.jit(self._post)

    # ------------------------------------------------------------------ cells and reset
    def cells(self, batch: int, obj: Any = -1, pattern: Any = -1, ratio: Any = None,
              traj: Any = 0) -> game.Cell:
        """Per-slot reset spec: fixed ids or -1 (random), speed interval (lo, hi]."""
        lo, hi = ratio if ratio is not None else (self.cfg.speed_ratio_low, self.cfg.speed_ratio_high)
        pat = pattern
        if isinstance(pattern, str):
            pat = movers.PATTERN_ID[pattern]
        if isinstance(obj, str):
            obj = objects.object_ids([obj])[0]
        full = lambda v, dt: jnp.broadcast_to(jnp.asarray(v, dt), (batch,))
        return game.Cell(obj=full(obj, jnp.int32), pattern=full(pat, jnp.int32),
                         ratio_lo=full(lo, jnp.float32), ratio_hi=full(hi, jnp.float32),
                         traj=full(traj, jnp.int32))

    def _reset_game(self, keys: jax.Array, cells: game.Cell) -> game.Game:
        n_obj = self.object_ids.shape[0]
        def one(k, c):
            g = game.reset(self.statics, k, c.replace(obj=jnp.where(c.obj >= 0, c.obj, -1)),
                           n_obj, self.patterns, self.traj)
            # random objects are drawn from the configured subset
            return g.replace(obj_id=jnp.where(c.obj >= 0, g.obj_id, self.object_ids[g.obj_id]))
        gm = jax.vmap(one)(keys, cells)
        return jax.vmap(self._fix_object_start)(gm)

    def _fix_object_start(self, g: game.Game) -> game.Game:
        # the object's rest height depends on the object drawn after the slot's id was resolved
        half = self.statics.half[g.obj_id]
        z0 = self.layout.plate_top + half[2]
        qpos = g.qpos.at[self.layout.obj_pos.start + 2].set(z0 + 0.0005)
        obs_r, obs_m, _ = game.observe(self.statics, qpos, g.obj_id)
        return g.replace(qpos=qpos, obj_z0=z0, obs_robot=obs_r, obs_mover=obs_m)

    def reset(self, key: jax.Array, batch: int | None = None, cells: game.Cell | None = None) -> State:
        if cells is None:
            cells = self.cells(batch)
        batch = cells.obj.shape[0]
        gm = self._reset_j(jax.random.split(key, batch), cells)
        if self.backend.name == "mjx":
            phys = jax.jit(jax.vmap(self.backend.init_one))(gm.qpos)
        else:
            phys = self.backend.init(np.asarray(gm.qpos, np.float64))
        return State(game=gm, phys=phys, final_obs_robot=gm.obs_robot, final_obs_mover=gm.obs_mover,
                     final_t=gm.t)

    # ------------------------------------------------------------------ step
    def _pre(self, gm: game.Game, a_robot: jax.Array, a_mover: jax.Array | None, scripted: bool,
             scripted_slots: int = 0):
        """Controls of both agents. `scripted`: every slot's mover is its scripted pattern;
        otherwise `a_mover` is a learned mover's, except in the first `scripted_slots` slots,
        which keep their scripted patterns (the mixed opponent of `run.scripted_share`). With
        `env.mover_base = "scripted"` or `"steer"` a learned mover's action bends its slot's scripted
        pattern."""
        B = a_robot.shape[0]
        mixed = not scripted and scripted_slots > 0
        residual = not scripted and self.cfg.mover_base != "none"

        def one(g, ar, am, own):
            if scripted or mixed or residual:
                xy, yaw = game.plate_pose(g.qpos, self.layout)
                mst, sa = movers.act(g.mover, xy, yaw, g.t, self.cfg, self.traj)
                g = g.replace(mover=mst)
            if scripted:
                am = sa
            else:
                am = game.learned_mover_action(self.cfg, am)
                if residual:
                    am = game.residual_mover_action(self.cfg, sa, am)
                if mixed:
                    am = jnp.where(own, sa, am)
            return game.controls(self.statics, g, ar, am)
        am = a_mover if a_mover is not None else jnp.zeros((B, 3))
        return jax.vmap(one)(gm, a_robot, am, jnp.arange(B) < scripted_slots)

    def robot_action(self, gm: game.Game, a_robot: jax.Array, reading: EnvConfig | None = None) -> jax.Array:
        """A learned robot's action as the velocity action `step` takes (EnvConfig.robot_action),
        read with `reading`'s action keys (a policy's own, see EnvConfig.with_action_reading)
        or else the environment's."""
        cfg = reading or self.cfg
        if cfg.robot_action == "velocity":
            return a_robot
        st = self.statics if reading is None else self.statics.replace(cfg=cfg)
        return jax.vmap(lambda g, a: game.target_action(st, g, a))(gm, a_robot)

    def _post(self, gm: game.Game, qpos, qvel, c_any, c_last):
        gm = jax.vmap(lambda g, *r: game.advance(self.statics, g, *r))(gm, qpos, qvel, c_any, c_last)
        done = gm.done
        keys = jax.vmap(lambda k: jax.random.split(k)[0])(gm.key)
        fresh = self._reset_game(keys, gm.cell)
        # keep this transition's rewards and flags; take the next episode's state where done
        fresh = fresh.replace(reward_robot=gm.reward_robot, reward_mover=gm.reward_mover,
                              terminated=gm.terminated, truncated=gm.truncated, success=gm.success,
                              fell=gm.fell, collided=gm.collided, in_box=gm.in_box, d12=gm.d12,
                              diverged=gm.diverged)
        new = jax.tree.map(lambda a, b: jnp.where(_bcast(done, a), a, b), fresh, gm)
        new = new.replace(key=jax.vmap(lambda k: jax.random.split(k)[1])(gm.key))
        return new, gm.obs_robot, gm.obs_mover, gm.t

    def _step_mjx(self, s: State, a_robot, a_mover, scripted: bool, scripted_slots: int = 0) -> State:
        gm, ctrl = self._pre(s.game, a_robot, a_mover, scripted, scripted_slots)
        phys, qpos, qvel, c_any, c_last = jax.vmap(self.backend.step_one)(s.phys, ctrl, gm.obj_id)
        new, fo_r, fo_m, ft = self._post(gm, qpos, qvel, c_any, c_last)
        phys = jax.vmap(self.backend.reset_where_one)(_done(new), phys, new.qpos)
        return State(game=new, phys=phys, final_obs_robot=fo_r, final_obs_mover=fo_m, final_t=ft)

    def step(self, s: State, a_robot: jax.Array, a_mover: jax.Array | None = None,
             scripted_slots: int = 0) -> State:
        """`a_mover=None`: scripted movers in every slot; else a learned mover's actions, which
        the first `scripted_slots` slots ignore for their scripted patterns."""
        scripted = a_mover is None
        if self.backend.name == "mjx":
            return self._step_j(s, a_robot, a_mover, scripted=scripted, scripted_slots=scripted_slots)
        gm, ctrl = self._pre_j(s.game, a_robot, a_mover, scripted=scripted, scripted_slots=scripted_slots)
        phys, qpos, qvel, c_any, c_last = self.backend.step(s.phys, np.asarray(ctrl), np.asarray(gm.obj_id))
        new, fo_r, fo_m, ft = self._post_j(gm, qpos, qvel, c_any, c_last)
        phys = self.backend.reset_where(np.asarray(_done(new)), phys, np.asarray(new.qpos, np.float64))
        return State(game=new, phys=phys, final_obs_robot=fo_r, final_obs_mover=fo_m, final_t=ft)


def _done(g: game.Game) -> jax.Array:
    return g.terminated | g.truncated


def _bcast(mask: jax.Array, x: jax.Array) -> jax.Array:
    return mask.reshape(mask.shape + (1,) * (x.ndim - mask.ndim))


def backends_mjx(model, tables, substeps):
    from .backends import MjxBackend
    return MjxBackend(model, tables, substeps)
