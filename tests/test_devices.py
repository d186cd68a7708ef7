"""Data parallelism (jax_env/devices.py) on 4 fake CPU devices: a training iteration and an
evaluation with the environments split over 4 devices give the numbers of the same total batch
on one device, to float tolerance (only the order of the cross-device sums differs)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np

SCRIPT = textwrap.dedent("""
    import json, sys
    import jax
    from jax_env.trainer import Trainer, from_map
    assert len(jax.local_devices()) == 4, jax.local_devices()
    out = {}
    for n in (1, 4):
        cfg = {"batch": 8, "unroll": 4, "seeds": 1, "seed": 3, "devices": n, "env": {"max_steps": 6},
               "robot": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2},
               "mover": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2}}
        t = Trainer(json.dumps(cfg))
        t.start("adversarial")
        m = [json.loads(t.iterate(0, 0.9, 0.9, 1e-3, 1e-3))]
        shards = len(t.carry.env.game.t.sharding.device_set)
        params = {k: from_map(mp)[k].tolist() for mp in t.get_state("robot") for k in from_map(mp) if k.startswith("params/")}
        ev = json.loads(t.evaluate(None, [0, 1, 2, 3], [3, 4, 5, 6], [0.1] * 4, [0.3] * 4, seed=5))
        out[n] = {"metrics": m, "params": params, "eval": ev, "shards": shards, "info": json.loads(t.info())["devices"]}
    json.dump(out, sys.stdout)
""")


def test_four_devices_match_one_device_of_the_same_total_batch():
    env = dict(os.environ)
    env["XLA_FLAGS"] = (env.get("XLA_FLAGS", "") + " --xla_force_host_platform_device_count=4").strip()
    env["JAX_PLATFORMS"] = "cpu"
    r = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=1500)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    one, four = out["1"], out["4"]
    assert (one["shards"], one["info"]) == (1, 1) and (four["shards"], four["info"]) == (4, 4)
    a, b = one["metrics"][0], four["metrics"][0]
    for k in ("robot_reward", "mover_reward", "robot_policy_loss", "robot_value_loss", "mover_value_loss"):
        np.testing.assert_allclose(a[k], b[k], rtol=1e-4, atol=1e-5, err_msg=k)
    assert one["params"].keys() == four["params"].keys()
    for k in one["params"]:
        np.testing.assert_allclose(one["params"][k], four["params"][k], rtol=1e-4, atol=1e-5, err_msg=k)
    assert one["eval"] == four["eval"]
