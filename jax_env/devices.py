"""Data parallelism over the local devices with JAX's own sharding: the environment batch axis
is split across a one-axis mesh, everything else (parameters, optimiser and observation
statistics) is replicated, and XLA's SPMD partitioner turns the batch means of the losses into
cross-device reductions, so the averaged gradients are those of the whole batch. The same code
runs on 1, 2, 4 or 8 devices; with one device nothing is placed and nothing changes.

    mesh = make_mesh(devices=0, batch=4096)   # all local devices (None: a single device)
    tree = shard(tree, mesh, batch=4096, axis=1)
"""

from __future__ import annotations

from typing import Any

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec as P

AXIS = "env"


def make_mesh(devices: int, batch: int) -> Mesh | None:
    """A mesh over the first `devices` local devices (0: all of them); None for one device."""
    local = jax.local_devices()
    n = len(local) if devices == 0 else devices
    if not 1 <= n <= len(local):
        raise ValueError(f"devices = {devices}, but this host has {len(local)} {local[0].platform} device(s)")
    if n == 1:
        return None
    if batch % n:
        raise ValueError(f"the batch of {batch} environments does not split evenly over {n} devices")
    return Mesh(np.array(local[:n]), (AXIS,))


def shardings(tree: Any, mesh: Mesh, batch: int, axis: int) -> Any:
    """Per leaf: split along `axis` where that axis is the batch, else replicate."""
    def one(x):
        split = getattr(x, "ndim", 0) > axis and x.shape[axis] == batch
        spec = P(*([None] * axis + [AXIS])) if split else P()
        return NamedSharding(mesh, spec)
    return jax.tree.map(one, tree)


def shard(tree: Any, mesh: Mesh | None, batch: int, axis: int) -> Any:
    if mesh is None:
        return tree
    return jax.device_put(tree, shardings(tree, mesh, batch, axis))


def constrain(tree: Any, mesh: Mesh | None, batch: int, axis: int) -> Any:
    """Inside jit: keeps the batch of an output split (the next call then compiles no new layout)."""
    if mesh is None:
        return tree
    return jax.lax.with_sharding_constraint(tree, shardings(tree, mesh, batch, axis))


def count(mesh: Mesh | None) -> int:
    return 1 if mesh is None else mesh.devices.size
