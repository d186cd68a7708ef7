"""One object on both backends (native MuJoCo, MJX on this CPU): how often it falls off the plate
with the gripper held 0.2 m above it, open, and in oracle episodes. Session 31 (the can's MJX
fall-offs, README): .venv/bin/python docs/results/h200_s31/can_passive.py tomato_soup_can
random_action 0.3 0.5 32"""
import sys, time
import jax, jax.numpy as jnp, numpy as np
from jax_env import oracle
from jax_env.config import EnvConfig
from jax_env.env import Env
obj = sys.argv[1]; pat = sys.argv[2]; lo, hi = float(sys.argv[3]), float(sys.argv[4]); n = int(sys.argv[5])
out = {}
for backend in ("native", "mjx"):
    env = Env(EnvConfig(), backend=backend)
    cells = env.cells(n, obj=obj, pattern=pat, ratio=(lo, hi))
    t = time.time()
    # passive: the gripper holds 0.2 m above the object, open (never touches it)
    s = env.reset(jax.random.key(7), cells=cells)
    a = jnp.tile(jnp.array([[0.0, 0.0, 1.0, 0.0, -1.0]]), (n, 1))
    fell = np.zeros(n, bool); done_once = np.zeros(n, bool)
    for i in range(env.cfg.max_steps):
        s = env.step(s, a)
        d = np.asarray(s.game.terminated | s.game.truncated)
        new = d & ~done_once
        fell[new] = np.asarray(s.game.fell)[new]
        done_once |= d
    r = oracle.run_episodes(env, jax.random.key(7), cells)
    out[backend] = {"passive_fell": float(fell.mean()), "oracle_success": float(r["success"].mean()),
                    "oracle_fell": float(r["fell"].mean()), "oracle_len": float(r["length"].mean()),
                    "s": round(time.time() - t, 1)}
    print(backend, out[backend], flush=True)
