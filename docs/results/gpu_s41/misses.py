"""Session 41 (issue 3): what the GPU-trained robots' misses are. For each policy and object, on
`hover.py`'s episodes (the test patterns at the speed intervals ending 0.1 / 0.3 / 0.5, 16 each,
192 per object, native MuJoCo): per episode that ends with the object off the plate, which robot
parts touched the object in its last 10 steps (the finger pads with the gripper open, the pads
with it closed, the hand or an arm link, or nothing: the plate threw it); per time-out, the share
of its steps with the gripper centre in the box and with the gripper closed (as `hover.py`).

usage: .venv/bin/python docs/results/gpu_s41/misses.py OBJECTS POLICY [POLICY ...]
"""
from __future__ import annotations

import importlib.util

import numpy as np

_spec = importlib.util.spec_from_file_location("hover", "docs/results/cpu_s40/hover.py")
hover = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(hover)  # configures the CPU and imports MJX quietly, as its header says

from jax_env.backend import Backend  # noqa: E402

WINDOW = 10  # steps before the fall (0.5 s)


def misses(b: Backend, meta: dict, tensors: dict, obj: list, pat: list, lo: list, hi: list) -> dict:
    (finished, success, length, coll, fell), seen = hover.trace(
        b, meta, tensors, obj, pat, lo, hi,
        {"in_box": lambda g: g.in_box, "closed": lambda g: g.closed_for > 0, "touch": lambda g: g.contact_any})
    ib, cl, touch = seen["in_box"], seen["closed"], seen["touch"]  # touch: [n, T, sensors], pads first
    falls = {"open_pads": 0, "closed_pads": 0, "hand_or_link": 0, "no_touch": 0}
    for i in np.nonzero(fell)[0]:
        a = max(0, int(length[i]) - WINDOW)
        t, c = touch[i, a:int(length[i])], cl[i, a:int(length[i])]
        pads = t[:, 0] | t[:, 1]
        falls["open_pads"] += bool((pads & ~c).any())
        falls["closed_pads"] += bool((pads & c).any())
        falls["hand_or_link"] += bool(t[:, 2:].any())
        falls["no_touch"] += not bool(t.any())
    out = (~success) & (~fell) & (length >= b.env.cfg.max_steps)
    rows = np.nonzero(out)[0]
    return {"episodes": len(obj), "success": float(success.mean()), "fell": int(fell.sum()), "falls_touched_by": falls,
            "timeouts": int(out.sum()),
            "timeout_in_box": round(float(ib[rows].mean()), 3) if len(rows) else None,
            "timeout_closed": round(float(cl[rows].mean()), 3) if len(rows) else None}


if __name__ == "__main__":
    hover.main(misses, __doc__)
