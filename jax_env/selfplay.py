"""Batched adversarial self-play on the device: both agents act in the MJX game for `T` steps
inside one `lax.scan`, giving each agent its segment of experience (`learner.Segment`).

The mover is either a learner (adversarial phase, finetuning against pool members) or the
scripted movers of each slot (`mover=None`: vanilla RL, the w/o-ADV ablation, evaluation).
"""

from __future__ import annotations

from typing import Any

import jax
import jax.numpy as jnp
from flax import struct

from . import learner
from .env import Env, State


@struct.dataclass
class Carry:
    env: State
    robot: Any                # robot network carry [B, ...]
    mover: Any                # mover network carry (None when scripted)
    done_prev: jax.Array      # [B] the current observation starts an episode


def init_carry(env_state: State, robot: learner.LearnerState, mover: learner.LearnerState | None) -> Carry:
    B = env_state.game.t.shape[0]
    g = env_state.game
    return Carry(env=env_state, robot=learner.init_carry(robot.cfg, g.obs_robot.shape[-1], B),
                 mover=None if mover is None else learner.init_carry(mover.cfg, g.obs_mover.shape[-1], B),
                 done_prev=jnp.ones(B, bool))


def rollout(env: Env, robot: learner.LearnerState, mover: learner.LearnerState | None, c: Carry,
            key: jax.Array, steps: int) -> tuple[Carry, learner.Segment, learner.Segment | None, dict]:
    """`steps` control steps of the batch; jit this with `env`, `steps` static (MJX backend)."""
    if env.backend.name != "mjx":
        raise ValueError("self-play rollouts run on the MJX backend (inside lax.scan)")

    def step(c: Carry, k):
        k_r, k_m = jax.random.split(k)
        g = c.env.game
        rc, ro = learner.act(robot, c.robot, g.obs_robot, c.done_prev, k_r)
        if mover is None:
            mc, mo, a_m = None, None, None
        else:
            mc, mo = learner.act(mover, c.mover, g.obs_mover, c.done_prev, k_m)
            a_m = mo["action"]
        s = env._step_mjx(c.env, ro["action"], a_m, scripted=mover is None)
        ng = s.game
        done = ng.terminated | ng.truncated
        out = {"obs_r": g.obs_robot, "obs_m": g.obs_mover, "done_prev": c.done_prev, "robot": ro, "mover": mo,
               "r_r": ng.reward_robot, "r_m": ng.reward_mover, "term": ng.terminated, "trunc": ng.truncated,
               "success": ng.success & done, "done": done, "length": jnp.where(done, s.final_t, 0)}
        return Carry(env=s, robot=rc, mover=mc, done_prev=done), out

    c_end, o = jax.lax.scan(step, c, jax.random.split(key, steps))
    k_b = jax.random.fold_in(key, 1)
    _, rb = learner.act(robot, c_end.robot, c_end.env.game.obs_robot, c_end.done_prev, k_b)
    seg_r = learner.Segment(obs=o["obs_r"], done_prev=o["done_prev"], raw=o["robot"]["raw"], logp=o["robot"]["logp"],
                            value=o["robot"]["value"], reward=o["r_r"], terminated=o["term"], truncated=o["trunc"],
                            carry0=c.robot, bootstrap=rb["value"])
    seg_m = None
    if mover is not None:
        _, mb = learner.act(mover, c_end.mover, c_end.env.game.obs_mover, c_end.done_prev, k_b)
        seg_m = learner.Segment(obs=o["obs_m"], done_prev=o["done_prev"], raw=o["mover"]["raw"],
                                logp=o["mover"]["logp"], value=o["mover"]["value"], reward=o["r_m"],
                                terminated=o["term"], truncated=o["trunc"], carry0=c.mover, bootstrap=mb["value"])
    episodes = jnp.maximum(o["done"].sum(), 1)
    stats = {"episodes": o["done"].sum(), "success_rate": o["success"].sum() / episodes,
             "episode_length": o["length"].sum() / episodes,
             "robot_reward": o["r_r"].mean(), "mover_reward": o["r_m"].mean()}
    return c_end, seg_r, seg_m, stats
