"""One native evaluation unit (the shipped GraspARL policy, 60 slots: the oval pattern × ten speed
intervals × six objects, up to 300 steps) timed two ways in one process: `selfplay.evaluate` (its
policy step and bookkeeping jitted, session 15) and the same step functions run op by op (the
evaluation before session 15). Prints JSON. Run from the repository root:
    .venv/bin/python docs/results/cpu_s15/eval_speed.py"""

import json
import time

import jax
import jax.numpy as jnp
from safetensors import safe_open
from safetensors.numpy import load_file

import jax_env  # noqa: F401  (the CPU XLA flags)
from jax_env import game, learner, selfplay
from jax_env.config import EnvConfig
from jax_env.env import Env
from jax_env.movers import PATTERN_ID
from jax_env.trainer import POLICY_PREFIXES, policy_template, unflatten

PATH = "policies/grasparl/robot.safetensors"
with safe_open(PATH, "np") as f:
    meta = f.metadata()
robot = unflatten(policy_template(meta["learner"], game.OBS_ROBOT, 5), load_file(PATH), POLICY_PREFIXES)
env = Env(EnvConfig(), backend="native")
n, steps = 60, 300
lo = [0.1 * (i % 10) for i in range(n)]
cells = env.cells(n, obj=[i // 10 for i in range(n)], pattern=[PATTERN_ID["oval"]] * n,
                  ratio=(lo, [x + 0.1 for x in lo]))
s0 = env.reset(jax.random.key(0), cells=cells)
key = jax.random.key(1)


def op_by_op():
    rc = learner.init_carry(robot.cfg, game.OBS_ROBOT, n)
    f = jnp.zeros(n, bool)
    s, done, acc = s0, jnp.ones(n, bool), (f, f, jnp.zeros(n, jnp.int32), f, f)
    for k in jax.random.split(key, steps):
        rc, a = selfplay._eval_act(env, None, robot, rc, s.game, done, k)
        s = env.step(s, a)
        done, acc = selfplay._eval_book(acc, s.game, s.final_t)
        if bool(acc[0].all()):
            break
    return {"success": acc[1], "length": jnp.where(acc[0], acc[2], steps)}


def timed(fn):
    t = time.perf_counter()
    r = jax.block_until_ready(fn())
    return round(time.perf_counter() - t, 2), r


jitted = lambda: selfplay.evaluate(env, robot, s0, key, steps)  # noqa: E731
out = {"jitted_first_s": timed(jitted)[0]}  # the first call compiles
out["jitted_s"], r_jit = timed(jitted)
out["op_by_op_s"], r_op = timed(op_by_op)  # compiles nothing
for name, r in (("jitted", r_jit), ("op_by_op", r_op)):
    out[f"{name}_successes"] = int(r["success"].sum())
    out[f"{name}_mean_length"] = round(float(r["length"].mean()), 1)
out["speed_up"] = round(out["op_by_op_s"] / out["jitted_s"], 1)
print(json.dumps(out))
