"""Writes units/*.json (device, episodes, seconds) for this folder's evaluations from their
eval.log lines: these runs predate the per-unit timing files. Devices per call, from the calls'
nvidia-smi output (calls.txt): main, all units, and ablation units 1-12 ran on an NVIDIA H100
80GB HBM3; ablation units 13-20 ran on an NVIDIA H200 after the H100 was taken back."""
import json
import pathlib
import re
import sys

H100, H200 = "NVIDIA H100 80GB HBM3", "NVIDIA H200"
run, units = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
for line in (run / "eval.log").read_text().splitlines():
    m = re.match(r"\[(\d+)/\d+\] (\S+) seed (\d+) (\S+): (\d+) episodes, SR [\d.]+, ([\d.]+) s", line)
    if m:
        k, method, seed, pattern, eps, sec = m.groups()
        device = H200 if run.name == "ablation" and int(k) > 12 else H100
        (units / f"{method}.seed{seed}.{pattern}.json").write_text(json.dumps(
            {"method": method, "device": device, "episodes": int(eps), "seconds": float(sec)}))
