"""Session 36: MJX on this CPU, every contact slot against the cap of 16, both compiled first
and then timed in turns (8 rounds of 5 control steps at batch 64 each, medians), so that this
machine's drift falls on both alike. The step is bench env's (scripted movers, random robot
actions, 10 substeps). usage: .venv/bin/python docs/results/cpu_s36/bench_mjx_cpu_ab.py"""
import statistics
import time

from jax_env.cpu import configure_cpu

configure_cpu()
import jax  # noqa: E402

from jax_env.config import EnvConfig  # noqa: E402
from jax_env.env import Env  # noqa: E402

B, N, ROUNDS = 64, 5, 8
runs = {}
for cap in (0, 16):
    env = Env(EnvConfig(max_contacts=cap))

    def body(s, k, env=env):
        a = jax.random.uniform(k, (B, 5), minval=-1.0, maxval=1.0)
        return env._step_mjx(s, a, None, scripted=True), ()

    run = jax.jit(lambda s, k, body=body: jax.lax.scan(body, s, jax.random.split(k, N))[0])
    s = jax.block_until_ready(run(env.reset(jax.random.key(0), batch=B), jax.random.key(1)))  # compile, settle
    runs[cap] = [run, s]
times = {0: [], 16: []}
for r in range(ROUNDS):
    for cap in (0, 16) if r % 2 == 0 else (16, 0):
        run, s = runs[cap]
        t0 = time.perf_counter()
        s = jax.block_until_ready(run(s, jax.random.key(2 + r)))
        times[cap].append(B * N / (time.perf_counter() - t0))
        runs[cap][1] = s
for cap in (0, 16):
    print(f"cap {cap}: median {statistics.median(times[cap]):.1f} control steps/s "
          f"(rounds: {', '.join(f'{x:.0f}' for x in times[cap])})")
print(f"ratio (median cap 16 / every slot): {statistics.median(times[16]) / statistics.median(times[0]):.2f}")
