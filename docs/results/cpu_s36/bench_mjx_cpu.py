"""Session 36: MJX on this CPU, batch 64, 20 control steps, every contact slot (0) against the
cap of 16, alternating in one process (what `grasparl bench env --backend mjx --batch 64
--steps 20 --max-contacts N` times; output: bench_mjx_cpu_64.txt, cap, control steps/s,
compile s). usage: .venv/bin/python docs/results/cpu_s36/bench_mjx_cpu.py"""
import json

from jax_env.cpu import configure_cpu

configure_cpu()
from jax_env import commands  # noqa: E402

for mc in [0, 16, 0, 16]:
    r = json.loads(commands.bench_env("mjx", 64, 20, max_contacts=mc))
    print(mc, round(r["control_steps_per_s"], 1), round(r["compile_s"], 1), flush=True)
