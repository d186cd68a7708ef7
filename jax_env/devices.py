"""Data parallelism with JAX's own sharding: the environment batch axis is split across a
one-axis mesh, everything else (parameters, optimiser and observation statistics) is
replicated, and XLA's SPMD partitioner turns the batch means of the losses into cross-device
reductions, so the averaged gradients are those of the whole batch. The same code runs on 1, 2,
4 or 8 devices; with one device nothing is placed and nothing changes.

Several hosts: every host runs the same program (`grasparl train ... --coordinator HOST:PORT
--processes N --process-id I`), `init_distributed` joins them with `jax.distributed`, and the
mesh spans every process's devices. Each process computes the same full arrays on the host and
`shard` hands each device its piece; `fetch` gathers outputs back (collectives over gloo on
CPUs, NCCL on GPUs).

    mesh = make_mesh(devices=0, batch=4096)   # all devices (None: a single device)
    tree = shard(tree, mesh, batch=4096, axis=1)
"""

from __future__ import annotations

from typing import Any

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec as P

AXIS = "env"


_JOINED = False


def init_distributed(spec: dict[str, Any] | None) -> None:
    """Joins the processes of a several-host run (`{coordinator, processes, process_id}`); must
    come before the first JAX computation of the process. None or one process: nothing."""
    global _JOINED
    spec = dict(spec or {})
    n = int(spec.get("processes", 1))
    if n <= 1 or _JOINED:
        return
    pid = int(spec.get("process_id", -1))
    if not 0 <= pid < n or not spec.get("coordinator"):
        raise ValueError(f"a run of {n} processes needs a coordinator address and a process id in 0..{n - 1}")
    # CPU devices of several processes talk through gloo (GPUs through NCCL whatever this says)
    jax.config.update("jax_cpu_collectives_implementation", "gloo")
    jax.distributed.initialize(coordinator_address=str(spec["coordinator"]), num_processes=n, process_id=pid)
    _JOINED = True


def make_mesh(devices: int, batch: int) -> Mesh | None:
    """A mesh over the first `devices` devices (0: all of them; every process's devices in a
    several-host run, where it takes all); None for one device."""
    avail = jax.devices() if jax.process_count() > 1 else jax.local_devices()
    n = len(avail) if devices == 0 else devices
    if not 1 <= n <= len(avail):
        raise ValueError(f"devices = {devices}, but there are {len(avail)} {avail[0].platform} device(s)")
    if jax.process_count() > 1 and n != len(avail):
        raise ValueError(f"a run of {jax.process_count()} processes uses all {len(avail)} devices (devices = 0)")
    if n == 1:
        return None
    if batch % n:
        raise ValueError(f"the batch of {batch} environments does not split evenly over {n} devices")
    return Mesh(np.array(avail[:n]), (AXIS,))


def shardings(tree: Any, mesh: Mesh, batch: int, axis: int) -> Any:
    """Per leaf: split along `axis` where that axis is the batch, else replicate."""
    def one(x):
        split = getattr(x, "ndim", 0) > axis and x.shape[axis] == batch
        spec = P(*([None] * axis + [AXIS])) if split else P()
        return NamedSharding(mesh, spec)
    return jax.tree.map(one, tree)


def _put_global(x: Any, sharding: NamedSharding) -> jax.Array:
    """A host array (the same on every process) as a global array: each process fills its own
    devices' pieces (device_put only reaches a process's own devices)."""
    if jax.dtypes.issubdtype(getattr(x, "dtype", np.float32), jax.dtypes.prng_key):
        return jax.random.wrap_key_data(_put_global(jax.random.key_data(x), sharding), impl=jax.random.key_impl(x))
    h = np.asarray(x)
    return jax.make_array_from_callback(h.shape, sharding, lambda idx: h[idx])


def shard(tree: Any, mesh: Mesh | None, batch: int, axis: int) -> Any:
    if mesh is None:
        return tree
    if jax.process_count() > 1:
        return jax.tree.map(_put_global, tree, shardings(tree, mesh, batch, axis))
    return jax.device_put(tree, shardings(tree, mesh, batch, axis))


def fetch(tree: Any) -> Any:
    """Device arrays to host numpy: `device_get`, and for an array spread over several processes
    a gather of every process's pieces (each process gets the whole)."""
    if jax.process_count() == 1:
        return jax.device_get(tree)
    from jax.experimental import multihost_utils

    def one(x: Any) -> Any:
        if isinstance(x, jax.Array) and not x.is_fully_addressable:
            return multihost_utils.process_allgather(x, tiled=True)
        return jax.device_get(x)
    return jax.tree.map(one, tree)


_COMPILED: set = set()


def call(f: Any, *args: Any, **static: Any) -> Any:
    """`f(*args, **static)` for a jitted `f` whose program holds collectives. With several
    processes, a program's first call compiles it alone and meets the other processes at a
    barrier before running it: gloo gives up on a peer after 30 s, and compiling the MJX step
    can take one host that much longer than another."""
    if jax.process_count() > 1:
        # one program per function, static arguments and argument shapes (an evaluation of
        # another slot count is another program)
        leaves, tree = jax.tree.flatten(args)
        avals = tuple((getattr(x, "shape", ()), str(getattr(x, "dtype", type(x)))) for x in leaves)
        key = (id(f), tuple(sorted(static.items())), tree, avals)
        if key not in _COMPILED:
            f.lower(*args, **static).compile()  # the call below finds it in the compilation cache
            from jax._src import distributed
            distributed.global_state.client.wait_at_barrier(f"grasparl-compiled-{len(_COMPILED)}", 3_600_000)
            _COMPILED.add(key)
    return f(*args, **static)


def agree(flag: bool) -> bool:
    """Process 0's value of a flag on every process (for decisions made by the clock, which
    must agree for the collectives that follow to match)."""
    if jax.process_count() == 1:
        return bool(flag)
    from jax.experimental import multihost_utils
    return bool(multihost_utils.broadcast_one_to_all(np.asarray(flag, np.int32)))


def constrain(tree: Any, mesh: Mesh | None, batch: int, axis: int) -> Any:
    """Inside jit: keeps the batch of an output split (the next call then compiles no new layout)."""
    if mesh is None:
        return tree
    return jax.lax.with_sharding_constraint(tree, shardings(tree, mesh, batch, axis))


def count(mesh: Mesh | None) -> int:
    return 1 if mesh is None else mesh.devices.size
