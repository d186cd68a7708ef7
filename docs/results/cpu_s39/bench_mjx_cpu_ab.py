"""Session 39 (issue 2): MJX on this CPU at several `[env]` physics settings, all compiled first and
then timed in turns (ROUNDS rounds of 5 control steps at batch 64 each, the order rotating, medians),
so that this machine's drift falls on every setting alike. The step is bench env's (scripted
movers, random robot actions, 10 substeps). Session 36's `../cpu_s36/bench_mjx_cpu_ab.py` for any
settings.

usage: .venv/bin/python docs/results/cpu_s39/bench_mjx_cpu_ab.py SETTING [SETTING ...]
       a setting is KEY=VALUE[,KEY=VALUE...] of `[env]` keys, or `default`, e.g.
       `default solver_iterations=6,ls_iterations=8 max_contacts=12`
"""
import contextlib
import json
import statistics
import sys
import time

from jax_env.cpu import configure_cpu

configure_cpu()
with contextlib.redirect_stdout(sys.stderr):  # MJX prints its optional Warp backend's failed import to stdout
    import mujoco.mjx  # noqa: E402, F401
import jax  # noqa: E402

from jax_env.config import EnvConfig  # noqa: E402
from jax_env.env import Env  # noqa: E402

B, N, ROUNDS = 64, 5, 8


def parse(setting: str) -> dict:
    if setting == "default":
        return {}
    out = {}
    for kv in setting.split(","):
        k, eq, v = kv.partition("=")
        if not eq:
            raise SystemExit(f"setting {setting!r}: {kv!r} is not KEY=VALUE")
        out[k] = json.loads(v)
    return out


def main() -> None:
    settings = sys.argv[1:]
    if len(settings) < 2:
        raise SystemExit(__doc__)
    runs = {}
    for name in settings:
        env = Env(EnvConfig.from_dict(parse(name)), backend="mjx")

        def body(s, k, env=env):
            a = jax.random.uniform(k, (B, 5), minval=-1.0, maxval=1.0)
            return env._step_mjx(s, a, None, scripted=True), ()

        run = jax.jit(lambda s, k, body=body: jax.lax.scan(body, s, jax.random.split(k, N))[0])
        s = jax.block_until_ready(run(env.reset(jax.random.key(0), batch=B), jax.random.key(1)))  # compile, settle
        runs[name] = [run, s]
    times: dict[str, list[float]] = {n: [] for n in settings}
    for r in range(ROUNDS):
        for name in settings[r % len(settings):] + settings[:r % len(settings)]:
            run, s = runs[name]
            t0 = time.perf_counter()
            s = jax.block_until_ready(run(s, jax.random.key(2 + r)))
            times[name].append(B * N / (time.perf_counter() - t0))
            runs[name][1] = s
    base = statistics.median(times[settings[0]])
    for name in settings:
        med = statistics.median(times[name])
        print(json.dumps({"setting": name, "median_control_steps_per_s": round(med, 1),
                          "ratio_to_first": round(med / base, 3),
                          "rounds": [round(x) for x in times[name]]}), flush=True)


if __name__ == "__main__":
    main()
