"""Data parallelism (jax_env/devices.py) on fake CPU devices: a training iteration and an
evaluation with the environments split over 4 devices of 2 processes of 2 devices each
(jax.distributed, as on several hosts) give the numbers of the same total batch on one device,
to float tolerance (only the order of the cross-device sums differs). The 4 devices of one
process run the same SPMD program with the batch placed by `device_put` instead of each
process's pieces; that placement, the device-count checks and a cross-device mean are tested
without MJX (two more MJX compilations of the same program, in the process that also compiles
the one-device pair, were the longest stretch of the suite's longest test)."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import textwrap

import numpy as np

SCRIPT = textwrap.dedent("""
    import json, os, sys
    import jax
    from jax_env.trainer import Trainer, from_map
    procs = int(os.environ.get("PROCESSES", "1"))
    # one process: one device of the same total batch; several: all of their devices
    cfg = {"batch": 8, "unroll": 4, "seeds": 1, "seed": 3, "devices": 1 if procs == 1 else 0,
           "env": {"max_steps": 6},
           "robot": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2},
           "mover": {"network": "mlp", "hidden": [16], "history": 2, "epochs": 1, "minibatches": 2}}
    if procs > 1:
        pid = int(os.environ["PROCESS_ID"])
        cfg["distributed"] = {"coordinator": os.environ["COORDINATOR"], "processes": procs, "process_id": pid}
    t = Trainer(json.dumps(cfg))
    t.start("adversarial")
    m = [json.loads(t.iterate(0, 0.9, 0.9, 1e-3, 1e-3))]
    shards = len(t.carry.env.game.t.sharding.device_set)
    params = {k: from_map(mp)[k].tolist() for mp in t.get_state("robot") for k in from_map(mp)
              if k.startswith("params/")}
    ev = json.loads(t.evaluate(None, [0, 1, 2, 3], [3, 4, 5, 6], [0.1] * 4, [0.3] * 4, seed=5))
    info = json.loads(t.info())
    # a clock-made decision is process 0's on every process
    agreed = t.agree(info["process_index"] == 0)
    out = {"metrics": m, "params": params, "eval": ev, "shards": shards, "info": info["devices"],
           "processes": info["processes"], "local": len(jax.local_devices()), "agreed": agreed}
    # to a file: gloo writes to the same stdout from C++, even into the middle of a line
    with open(os.environ["RESULT"], "w") as f:
        json.dump(out, f)
""")


def _env(devices: int) -> dict[str, str]:
    env = dict(os.environ)
    env["XLA_FLAGS"] = (env.get("XLA_FLAGS", "") + f" --xla_force_host_platform_device_count={devices}").strip()
    env["JAX_PLATFORMS"] = "cpu"
    return env


def _same(a: dict, b: dict) -> None:
    for k in ("robot_reward", "mover_reward", "robot_policy_loss", "robot_value_loss", "mover_value_loss"):
        np.testing.assert_allclose(a["metrics"][0][k], b["metrics"][0][k], rtol=1e-4, atol=1e-5, err_msg=k)
    assert a["params"].keys() == b["params"].keys()
    for k in a["params"]:
        np.testing.assert_allclose(a["params"][k], b["params"][k], rtol=1e-4, atol=1e-5, err_msg=k)
    assert a["eval"] == b["eval"]


def test_four_devices_and_two_processes_match_one_device_of_the_same_total_batch(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    one_json, process_json = tmp_path / "one.json", [tmp_path / f"process{i}.json" for i in range(2)]
    # the two processes of 2 devices start first and run beside the one-process script
    multi = [subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, env={**_env(2), "PROCESSES": "2", "PROCESS_ID": str(i),
                                              "COORDINATOR": f"127.0.0.1:{port}", "RESULT": str(process_json[i])})
             for i in range(2)]
    r = subprocess.run([sys.executable, "-c", SCRIPT], env={**_env(4), "RESULT": str(one_json)},
                       capture_output=True, text=True, timeout=1500)
    outs = [p.communicate(timeout=1500) for p in multi]
    assert r.returncode == 0, r.stderr[-3000:]
    for p, (_, err) in zip(multi, outs):
        assert p.returncode == 0, err[-3000:]
    one = json.loads(one_json.read_text())
    assert (one["shards"], one["info"]) == (1, 1)
    # every process of the two-process run holds the whole result; process 0's value is agreed
    parts = [json.loads(p.read_text()) for p in process_json]
    for k, part in enumerate(parts):
        assert (part["shards"], part["info"], part["processes"], part["local"]) == (4, 4, 2, 2)
        assert part["agreed"] is True, k
        _same(one, part)


PLACEMENT = textwrap.dedent("""
    import jax, numpy as np
    from jax.sharding import PartitionSpec as P
    from jax_env import devices as d
    assert d.make_mesh(1, 8) is None and d.count(None) == 1
    for bad, why in (((5, 8), "there are 4 cpu device(s)"), ((3, 8), "does not split evenly")):
        try:
            d.make_mesh(*bad)
            raise SystemExit(f"make_mesh{bad} passed")
        except ValueError as e:
            assert why in str(e), e
    assert [x.id for x in d.make_mesh(2, 8).devices] == [0, 1]
    mesh = d.make_mesh(0, 8)
    assert d.count(mesh) == 4
    x = np.arange(24.0).reshape(3, 8)
    tree = d.shard({"batch": x, "shared": np.ones(3), "key": jax.random.key(1)}, mesh, batch=8, axis=1)
    assert tree["batch"].sharding.spec == P(None, d.AXIS) and tree["shared"].sharding.is_fully_replicated
    assert tree["key"].sharding.is_fully_replicated
    assert jax.random.key_data(tree["key"]).tolist() == jax.random.key_data(jax.random.key(1)).tolist()
    # each device holds its two columns of every row
    for piece in tree["batch"].addressable_shards:
        np.testing.assert_array_equal(np.asarray(piece.data), x[piece.index])
        assert piece.data.shape == (3, 2)
    np.testing.assert_array_equal(d.fetch(tree)["batch"], x)
    # a batch mean inside jit becomes a cross-device reduction; the output keeps its split
    f = jax.jit(lambda t: (t["batch"].mean(axis=1), d.constrain(t["batch"] * 2, mesh, 8, axis=1)))
    mean, twice = f(tree)
    np.testing.assert_allclose(np.asarray(mean), x.mean(axis=1), rtol=1e-6)
    assert twice.sharding.spec == P(None, d.AXIS) and d.agree(True) is True
    print("ok")
""")


def test_one_process_places_the_batch_over_its_devices_and_checks_their_count():
    r = subprocess.run([sys.executable, "-c", PLACEMENT], env=_env(4), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stderr[-3000:]
