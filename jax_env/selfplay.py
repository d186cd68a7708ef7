"""Batched adversarial self-play on the device: both agents act in the MJX game for `T` steps
inside one `lax.scan`, giving each agent its segment of experience (`learner.Segment`).

The mover is either a learner (adversarial phase), a frozen pool member (finetuning, optionally
with SPEC §2's per-episode observation delay/hold and action repeat, `Augment`), or the scripted
movers of each slot (`mover=None`: vanilla RL, the w/o-ADV ablation, evaluation). In the
adversarial phase some slots may keep scripted patterns (`scripted_slots`, the first ones) and the
next `pool_slots` play a frozen pool member (`opponent`: fictitious self-play); the learning mover
plays, and learns from, the rest.
"""

from __future__ import annotations

import functools
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from . import learner
from .config import EnvConfig
from .env import Env, State


@struct.dataclass
class Augment:
    """Per-episode perturbation of a frozen mover (finetuning): it sees the observation of
    `delay` steps ago, refreshed only every `hold` steps, and repeats each action `repeat` steps."""
    delay: jax.Array          # [B] int in [0, D]
    hold: jax.Array           # [B] int in [1, K]
    repeat: jax.Array         # [B] int in [1, R]
    buf: jax.Array            # [B, D + 1, obs] recent observations, newest first
    seen: jax.Array           # [B, obs] the observation the mover acts on
    action: jax.Array         # [B, 3] the action being repeated
    t: jax.Array              # [B] steps into the episode
    limits: tuple[int, int, int] = struct.field(pytree_node=False, default=(0, 1, 1))


@struct.dataclass
class Carry:
    env: State
    robot: Any                # robot network carry [B, ...]
    mover: Any                # mover network carry (None when scripted)
    done_prev: jax.Array      # [B] the current observation starts an episode
    ret_robot: jax.Array      # [B] return of the running episode so far
    ret_mover: jax.Array
    aug: Augment | None = None
    opponent: Any = None      # the frozen pool opponent's network carry (adversarial pool slots)


def init_augment(batch: int, obs_dim: int, max_delay: int, max_hold: int, max_repeat: int) -> Augment:
    z = jnp.zeros(batch, jnp.int32)
    return Augment(delay=z, hold=z + 1, repeat=z + 1, buf=jnp.zeros((batch, max_delay + 1, obs_dim)),
                   seen=jnp.zeros((batch, obs_dim)), action=jnp.zeros((batch, 3)), t=z,
                   limits=(max_delay, max_hold, max_repeat))


def init_carry(env_state: State, robot: learner.LearnerState, mover: learner.LearnerState | None,
               augment: tuple[int, int, int] | None = None, opponent: bool = False) -> Carry:
    """`opponent`: also a carry for a frozen pool opponent of the mover's network (pool slots)."""
    B = env_state.game.t.shape[0]
    g = env_state.game
    z = jnp.zeros(B)
    aug = None if augment is None else init_augment(B, g.obs_mover.shape[-1], *augment)
    mover_carry = lambda: learner.init_carry(mover.cfg, g.obs_mover.shape[-1], B)
    return Carry(env=env_state, robot=learner.init_carry(robot.cfg, g.obs_robot.shape[-1], B),
                 mover=None if mover is None else mover_carry(),
                 done_prev=jnp.ones(B, bool), ret_robot=z, ret_mover=z, aug=aug,
                 opponent=mover_carry() if opponent and mover is not None else None)


def _perceive(a: Augment, obs: jax.Array, start: jax.Array, key: jax.Array) -> Augment:
    """New episode: draw delay/hold/repeat; then push `obs` and pick what the mover sees."""
    D, K, R = a.limits
    B = obs.shape[0]
    kd, kh, kr = jax.random.split(key, 3)
    draw = lambda k, lo, hi: jax.random.randint(k, (B,), lo, hi + 1)
    s = start
    delay = jnp.where(s, draw(kd, 0, D), a.delay)
    hold = jnp.where(s, draw(kh, 1, K), a.hold)
    repeat = jnp.where(s, draw(kr, 1, R), a.repeat)
    t = jnp.where(s, 0, a.t)
    old = jnp.where(s[:, None, None], obs[:, None, :], a.buf)
    buf = jnp.concatenate([obs[:, None, :], old[:, :-1]], axis=1)
    delayed = jnp.take_along_axis(buf, delay[:, None, None], axis=1)[:, 0]
    seen = jnp.where(((t % hold) == 0)[:, None], delayed, a.seen)
    return a.replace(delay=delay, hold=hold, repeat=repeat, buf=buf, seen=seen, t=t)


def _act(env: Env, robot: learner.LearnerState, mover: learner.LearnerState | None, c: Carry, k: jax.Array,
         opponent: learner.LearnerState | None = None, pool: tuple[int, int] = (0, 0)):
    """Both agents' actions for the current observations (the mover's through its perturbation
    in finetuning); the robot's as the velocity action the environment executes. With an
    `opponent`, slots `pool[0]:pool[1]` take its action instead of the mover's."""
    k_r, k_m, k_a = jax.random.split(k, 3)
    g = c.env.game
    rc, ro = learner.act(robot, c.robot, g.obs_robot, c.done_prev, k_r)
    aug = c.aug
    if mover is None:
        mc, mo, a_m = None, None, None
    else:
        obs_m = g.obs_mover
        if aug is not None:
            aug = _perceive(aug, obs_m, c.done_prev, k_a)
            obs_m = aug.seen
        mc, mo = learner.act(mover, c.mover, obs_m, c.done_prev, k_m)
        a_m = mo["action"]
        if aug is not None:
            a_m = jnp.where(((aug.t % aug.repeat) == 0)[:, None], a_m, aug.action)
            aug = aug.replace(action=a_m, t=aug.t + 1)
    oc = None
    if opponent is not None and mover is not None:
        # the whole batch through the small mover network is cheaper than gathering the slots;
        # the mover's key, so a slot draws the same noise whichever policy plays it
        oc, oo = learner.act(opponent, c.opponent, g.obs_mover, c.done_prev, k_m)
        slot = jnp.arange(a_m.shape[0])
        a_m = jnp.where(((slot >= pool[0]) & (slot < pool[1]))[:, None], oo["action"], a_m)
    return (rc, ro, mc, mo, aug, oc), env.robot_action(g, ro["action"]), a_m


def _after(c: Carry, acted: tuple, s: State, train_mover: bool) -> tuple[Carry, dict]:
    """The bookkeeping of one step: returns, done flags and what the segments record."""
    rc, ro, mc, mo, aug, oc = acted
    g, ng = c.env.game, s.game
    done = ng.terminated | ng.truncated
    ret_r = c.ret_robot + ng.reward_robot
    ret_m = c.ret_mover + ng.reward_mover
    out = {"obs_r": g.obs_robot, "obs_m": g.obs_mover, "done_prev": c.done_prev, "robot": ro,
           "mover": mo if train_mover else None,
           "r_r": ng.reward_robot, "r_m": ng.reward_mover, "term": ng.terminated, "trunc": ng.truncated,
           "success": ng.success & done, "fell": ng.fell & done, "done": done, "length": jnp.where(done, s.final_t, 0),
           "ret_r": jnp.where(done, ret_r, 0.0), "ret_m": jnp.where(done, ret_m, 0.0),
           "diverged": ng.diverged}
    nc = Carry(env=s, robot=rc, mover=mc, done_prev=done, ret_robot=jnp.where(done, 0.0, ret_r),
               ret_mover=jnp.where(done, 0.0, ret_m), aug=aug, opponent=oc)
    return nc, out


def _finish(robot: learner.LearnerState, mover: learner.LearnerState | None, c0: Carry, c_end: Carry,
            o: dict, key: jax.Array, train_mover: bool, scripted_slots: int = 0, pool_slots: int = 0):
    """Both agents' segments (time major) and the rollout statistics from the stacked steps.
    The mover's segment leaves out the first `scripted_slots + pool_slots` environments: their
    plates followed scripted patterns or a pool opponent, not its actions, so they are no
    experience of its own."""
    k_b = jax.random.fold_in(key, 1)
    _, rb = learner.act(robot, c_end.robot, c_end.env.game.obs_robot, c_end.done_prev, k_b)
    seg_r = learner.Segment(obs=o["obs_r"], done_prev=o["done_prev"], raw=o["robot"]["raw"], logp=o["robot"]["logp"],
                            value=o["robot"]["value"], reward=o["r_r"], terminated=o["term"], truncated=o["trunc"],
                            carry0=c0.robot, bootstrap=rb["value"])
    seg_m = None
    if mover is not None and train_mover:
        _, mb = learner.act(mover, c_end.mover, c_end.env.game.obs_mover, c_end.done_prev, k_b)
        k = scripted_slots + pool_slots
        own = lambda x: x[:, k:]          # [T, B, ...] -> the mover's own environments
        seg_m = learner.Segment(obs=own(o["obs_m"]), done_prev=own(o["done_prev"]), raw=own(o["mover"]["raw"]),
                                logp=own(o["mover"]["logp"]), value=own(o["mover"]["value"]), reward=own(o["r_m"]),
                                terminated=own(o["term"]), truncated=own(o["trunc"]),
                                carry0=jax.tree.map(lambda x: x[k:], c0.mover), bootstrap=mb["value"][k:])
    n_done = o["done"].sum()
    episodes = jnp.maximum(n_done, 1)
    # fall_rate: adversarially trained robots knock the object off 2-3x as often as vanilla RL's
    # in evaluation (docs/results/cpu_s23), so training logs it too
    stats = {"episodes": n_done, "success_rate": o["success"].sum() / episodes,
             "fall_rate": o["fell"].sum() / episodes,
             "episode_length": o["length"].sum() / episodes,
             "robot_return": o["ret_r"].sum() / episodes, "mover_return": o["ret_m"].sum() / episodes,
             "robot_reward": o["r_r"].mean(), "mover_reward": o["r_m"].mean(),
             "diverged": o["diverged"].sum()}
    if mover is not None and scripted_slots + pool_slots > 0:
        # the robot against the learned mover alone (success_rate mixes in the other slots)
        k = scripted_slots + pool_slots
        stats["success_rate_mover"] = o["success"][:, k:].sum() / jnp.maximum(o["done"][:, k:].sum(), 1)
    if mover is not None and pool_slots > 0:
        # the pool opponent's games, for its win rate in the pool (`Pool::record`)
        pool = slice(scripted_slots, scripted_slots + pool_slots)
        stats["episodes_pool"] = o["done"][:, pool].sum()
        stats["success_rate_pool"] = o["success"][:, pool].sum() / jnp.maximum(o["done"][:, pool].sum(), 1)
    return seg_r, seg_m, stats


def rollout(env: Env, robot: learner.LearnerState, mover: learner.LearnerState | None, c: Carry,
            key: jax.Array, steps: int, train_mover: bool = True, scripted_slots: int = 0,
            opponent: learner.LearnerState | None = None, pool_slots: int = 0
            ) -> tuple[Carry, learner.Segment, learner.Segment | None, dict]:
    """`steps` control steps of the batch; jit this with `env`, `steps` static (MJX backend).
    `train_mover=False` (a frozen mover) skips the mover's segment; with a mover, the first
    `scripted_slots` environments keep their scripted patterns (`Env.step`) and the next
    `pool_slots` play `opponent` (`c` needs its carry: `init_carry(..., opponent=True)`)."""
    if env.backend.name != "mjx":
        raise ValueError("rollout runs on the MJX backend (inside lax.scan); see NativeRollout")
    opp, pool = _pool(opponent, pool_slots, scripted_slots)

    def step(c: Carry, k):
        acted, a_r, a_m = _act(env, robot, mover, c, k, opp, pool)
        s = env._step_mjx(c.env, a_r, a_m, scripted=mover is None, scripted_slots=scripted_slots)
        return _after(c, acted, s, train_mover)

    c_end, o = jax.lax.scan(step, c, jax.random.split(key, steps))
    seg_r, seg_m, stats = _finish(robot, mover, c, c_end, o, key, train_mover, scripted_slots, pool[1] - pool[0])
    return c_end, seg_r, seg_m, stats


def _pool(opponent: learner.LearnerState | None, pool_slots: int, scripted_slots: int
          ) -> tuple[learner.LearnerState | None, tuple[int, int]]:
    """The opponent and its slot range, or none when there are no pool slots."""
    if opponent is None or pool_slots == 0:
        return None, (0, 0)
    return opponent, (scripted_slots, scripted_slots + pool_slots)


class NativeRollout:
    """The same rollout on the native MuJoCo CPU backend: the physics is C code outside JAX, so
    each step is a jitted act, `mujoco.rollout` of the batch, and a jitted bookkeeping step; the
    game logic and the segments are those of `rollout`. The carry's physics state stays numpy
    (float64), outside every jitted function."""

    def __init__(self, env: Env, train_mover: bool, scripted_slots: int = 0, pool_slots: int = 0):
        if env.backend.name != "native":
            raise ValueError("NativeRollout needs the native backend")
        self.env = env
        self.pool_slots = pool_slots

        def act(robot, mover, opponent, c, k):
            opp, pool = _pool(opponent, pool_slots, scripted_slots)
            acted, a_r, a_m = _act(env, robot, mover, c, k, opp, pool)
            gm, ctrl = env._pre(c.env.game, a_r, a_m, scripted=mover is None, scripted_slots=scripted_slots)
            return acted, gm, ctrl

        def post(c, acted, gm, qpos, qvel, c_any, c_last):
            new, fo_r, fo_m, ft = env._post(gm, qpos, qvel, c_any, c_last)
            s = State(game=new, phys=None, final_obs_robot=fo_r, final_obs_mover=fo_m, final_t=ft)
            return _after(c, acted, s, train_mover)

        self._act = jax.jit(act)
        self._post = jax.jit(post)
        self._finish = jax.jit(lambda r, m, c0, c1, o, k, p: _finish(r, m, c0, c1, o, k, train_mover, scripted_slots,
                                                                      p), static_argnums=6)

    def __call__(self, robot, mover, c: Carry, key: jax.Array, steps: int, opponent=None):
        phys = c.env.phys
        c = c.replace(env=c.env.replace(phys=None))
        c0, outs = c, []
        backend = self.env.backend
        for k in jax.random.split(key, steps):
            acted, gm, ctrl = self._act(robot, mover, opponent, c, k)
            phys, qpos, qvel, c_any, c_last = backend.step(phys, np.asarray(ctrl), np.asarray(gm.obj_id))
            c, out = self._post(c, acted, gm, qpos, qvel, c_any, c_last)
            g = c.env.game
            phys = backend.reset_where(np.asarray(g.terminated | g.truncated), phys, np.asarray(g.qpos, np.float64))
            outs.append(out)
        o = jax.tree.map(lambda *x: jnp.stack(x), *outs)
        seg_r, seg_m, stats = self._finish(robot, mover, c0, c, o, key, 0 if opponent is None else self.pool_slots)
        return c.replace(env=c.env.replace(phys=phys)), seg_r, seg_m, stats


def _eval_act(env: Env, reading: EnvConfig | None, robot: learner.LearnerState, rc: Any, gm: Any,
              done_prev: jax.Array, k: jax.Array) -> tuple[Any, jax.Array]:
    rc, ro = learner.act(robot, rc, gm.obs_robot, done_prev, k, deterministic=True)
    return rc, env.robot_action(gm, ro["action"], reading)


def _eval_book(acc: tuple, g: Any, final_t: jax.Array) -> tuple[jax.Array, tuple]:
    """After a step to game state `g`: which slots are done, and each slot's first episode's
    outcome so far (finished, success, length, collided, fell)."""
    finished, success, length, coll, fell = acc
    done = g.terminated | g.truncated
    live = ~finished
    first = live & done
    return done, (finished | done, success | (first & g.success), jnp.where(first, final_t, length),
                  coll | (live & g.collided), fell | (first & g.fell))


def _eval_act_seeds(env: Env, reading: EnvConfig | None, robots: learner.LearnerState, seeds: int,
                    rc: Any, gm: Any, done_prev: jax.Array, k: jax.Array) -> tuple[Any, jax.Array]:
    """`_eval_act` for `seeds` policies (leading axis of `robots`) on a batch laid out slot-major
    (entry `i * seeds + s` is slot i under seed s's policy): only the small policy step is
    vmapped over seeds, the environment steps the flat batch."""
    split = lambda x: x.reshape((-1, seeds) + x.shape[1:])
    merge = lambda x: x.reshape((-1,) + x.shape[2:])
    one = lambda r, c, g, d: _eval_act(env, reading, r, c, g, d, k)
    rc, a = jax.vmap(one, in_axes=(0, 1, 1, 1), out_axes=1)(
        robots, jax.tree.map(split, rc), jax.tree.map(split, gm), split(done_prev))
    return jax.tree.map(merge, rc), merge(a)


def _eval_step(env: Env, act: Any, c: tuple, k: jax.Array) -> tuple:
    s, rc, done_prev, *acc = c
    rc, a = act(rc, s.game, done_prev, k)
    s = env._step_mjx(s, a, None, scripted=True)
    done, acc = _eval_book(tuple(acc), s.game, s.final_t)
    return (s, rc, done, *acc)


@functools.lru_cache(maxsize=16)
def stepwise_eval_fns(env: Env, reading: EnvConfig | None) -> tuple[Any, Any]:
    """The deterministic policy step `(robot, carry, game, done_prev, key) -> (carry, action)` and
    the bookkeeping of `evaluate`, jitted once per environment and action reading, for loops
    that step the environment from Python (the native backend, recordings): run op by op they
    cost ~160 ms a step at batch 60 on 2 CPU cores, ten times the native physics step."""
    return jax.jit(functools.partial(_eval_act, env, reading)), jax.jit(_eval_book)


def evaluate(env: Env, robot: learner.LearnerState, s: State, key: jax.Array, steps: int,
             reading: EnvConfig | None = None, seeds: int | None = None) -> dict[str, jax.Array]:
    """The first episode of every slot with the deterministic robot policy against the slots'
    scripted movers: success, length, collision and fall-off per slot. `reading`: the policy's
    action reading when it is not the environment's (EnvConfig.with_action_reading). `seeds`:
    `robot` holds that many policies (leading axis), each plays every slot, and each result has
    a leading seed axis (MJX only).

    On MJX the whole evaluation is one `lax.scan` (jit it with `steps` and `seeds` static); on
    the native CPU backend the physics is C code outside JAX, so the steps run as a Python loop
    of jitted policy steps, native physics steps and jitted bookkeeping, ending early once every
    slot has finished."""
    n = s.game.t.shape[0]
    if seeds is not None:
        if env.backend.name != "mjx":
            raise ValueError("evaluate(seeds=...) runs on the MJX backend; loop over the seeds on the native one")
        # Every seed's copy of the slots in one flat batch, slot-major so that slots sharded over
        # devices stay contiguous. vmapping the whole scan over seeds instead made JAX batch the
        # traced MJX step again (twice, to a fixed point of the carry): 79 s of tracing against
        # about 30 s on 2 CPU cores.
        s = jax.tree.map(lambda x: jnp.repeat(x, seeds, axis=0), s)
    B = s.game.t.shape[0]
    carry0 = learner.init_carry(robot.cfg, s.game.obs_robot.shape[-1], B)
    f = jnp.zeros(B, bool)
    init = (s, carry0, jnp.ones(B, bool), f, f, jnp.zeros(B, jnp.int32), f, f)
    keys = jax.random.split(key, steps)
    if env.backend.name == "mjx":
        if seeds is None:
            act = functools.partial(_eval_act, env, reading, robot)
        else:
            act = functools.partial(_eval_act_seeds, env, reading, robot, seeds)
        c, _ = jax.lax.scan(lambda c, k: (_eval_step(env, act, c, k), ()), init, keys)
        acc = c[3:]
    else:
        act, book = stepwise_eval_fns(env, reading)
        # the physics state stays numpy (float64) outside the jitted functions
        rc, done, acc = carry0, init[2], init[3:]
        for k in keys:
            rc, a = act(robot, rc, s.game, done, k)
            s = env.step(s, a)
            done, acc = book(acc, s.game, s.final_t)
            if bool(acc[0].all()):
                break
    finished, success, length, coll, fell = acc
    out = {"finished": finished, "success": success, "length": jnp.where(finished, length, steps),
           "collided": coll, "fell": fell}
    if seeds is not None:
        out = {k: v.reshape(n, seeds).T for k, v in out.items()}
    return out
