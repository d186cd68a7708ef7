"""Start-up costs on the CPU (session 17): the seconds before the first step of each part, in a
fresh process each, with no persistent compilation cache: constructing an environment, its
first native reset + step (tracing and compiling the game logic), and a 2-seed MJX trainer's
first `iterate` and first `evaluate` (tracing and compiling the MJX game).

usage: python docs/results/cpu_s17/startup.py [--repeat N]   (prints one JSON line per repeat)
Run it from another checkout (a git worktree of an older commit, with the built extension) to
compare two versions in one sitting, alternating them."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

CHILD = r"""
import json, os, sys, time
t0 = time.perf_counter()
import jax, jax.numpy as jnp
from jax_env.config import EnvConfig
from jax_env.env import Env
out = {"import_s": time.perf_counter() - t0}
t = time.perf_counter(); env = Env(EnvConfig(), backend="native"); out["env_s"] = time.perf_counter() - t
t = time.perf_counter()
s = env.reset(jax.random.key(0), batch=8); s = env.step(s, jnp.zeros((8, 5))); jax.block_until_ready(s.game)
out["native_first_step_s"] = time.perf_counter() - t
from jax_env.trainer import Trainer
cfg = {"batch": 8, "unroll": 4, "seeds": 2, "seed": 3, "devices": 1, "env": {"max_steps": 6},
       "robot": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2},
       "mover": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2}}
t = time.perf_counter(); tr = Trainer(json.dumps(cfg)); tr.start("adversarial"); out["trainer_s"] = time.perf_counter() - t
t = time.perf_counter(); tr.iterate(0, 0.9, 0.9, 1e-3, 1e-3); out["mjx_first_iterate_s"] = time.perf_counter() - t
t = time.perf_counter(); tr.evaluate(None, [0, 1, 2, 3], [3, 4, 5, 6], [0.1] * 4, [0.3] * 4, seed=5)
out["mjx_first_evaluate_s"] = time.perf_counter() - t
print(json.dumps({k: round(v, 1) for k, v in out.items()}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    env = {k: v for k, v in os.environ.items() if k not in ("GRASPARL_JAX_CACHE", "JAX_COMPILATION_CACHE_DIR")}
    env["JAX_PLATFORMS"] = "cpu"
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = bool(subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                                text=True).stdout.strip())
    for _ in range(args.repeat):
        r = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True, env=env)
        if r.returncode != 0:
            sys.exit(r.stderr[-2000:])
        row = json.loads(r.stdout.strip().splitlines()[-1])
        print(json.dumps({"commit": commit + ("+changes" if dirty else ""), "cwd": os.getcwd(), **row}), flush=True)


if __name__ == "__main__":
    main()
