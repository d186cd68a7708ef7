"""Writes one recorded episode as a rerun recording (`.rrd`), for `grasparl record`.

The Rust side (`orchestrator/src/record.rs`) runs the episode and hands over its frames as plain
arrays, once per recording; this module only turns them into rerun entities. Python's rerun-sdk
(a prebuilt wheel) replaced the Rust `rerun` crate, whose dependency tree was 83 % of the
extension's compile work (docs/BENCHMARKS.md, "The test suite"). View a file with `rerun FILE.rrd`
(the viewer ships in the same wheel).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .files import write_atomic

# Every array has one row per control step (N rows).
FRAME_FIELDS: dict[str, int] = {
    "tcp": 3,  # gripper centre, world frame (m)
    "jaw": 1,  # finger opening (m)
    "obj_pos": 3,  # object centre (m)
    "obj_quat": 4,  # object orientation, w x y z
    "half": 3,  # object box half sizes (m)
    "plate": 3,  # plate x, y (world) and yaw
    "grasp": 4,  # aimed-at grasp: TCP x y z and jaw yaw; NaN where the method aims at none
}


def _frames(frames: dict[str, object]) -> dict[str, np.ndarray]:
    """Checks names and shapes (the Rust side builds them; a mismatch is a bug, said plainly)."""
    unknown = set(frames) - set(FRAME_FIELDS)
    if unknown:
        raise ValueError(f"unknown frame fields: {sorted(unknown)}")
    out: dict[str, np.ndarray] = {}
    n = None
    for name, width in FRAME_FIELDS.items():
        if name not in frames:
            raise ValueError(f"frame field {name!r} missing")
        a = np.asarray(frames[name], dtype=np.float64).reshape(-1, width)
        if n is not None and len(a) != n:
            raise ValueError(f"frame field {name!r} has {len(a)} rows, the others {n}")
        n = len(a)
        out[name] = a
    return out


def write_rrd(path: str | os.PathLike[str], title: str, frames: dict[str, object]) -> None:
    """Writes the frames to `path` atomically (`files.write_atomic`: a half-written file never
    replaces the old one)."""
    try:
        import rerun as rr  # imported here: only `grasparl record` needs it
    except ImportError as e:
        raise ImportError("grasparl record writes .rrd files with rerun's Python SDK: "
                          "pip install rerun-sdk==0.36.3 (requirements.txt pins it)") from e

    write_atomic(path, _encode(rr, title, _frames(frames)))


def _encode(rr: Any, title: str, f: dict[str, np.ndarray]) -> bytes:
    """The entities of every step as the bytes of an `.rrd` file (rerun's in-memory sink)."""
    rec = rr.RecordingStream("grasparl")
    stream = rec.binary_stream()
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("title", rr.TextDocument(title), static=True)
    tcp = f["tcp"].astype(np.float32)
    plate = np.column_stack([f["plate"][:, :2], np.zeros(len(tcp))]).astype(np.float32)
    for i in range(len(tcp)):
        rec.set_time("step", sequence=i)
        rec.log("world/gripper", rr.Points3D(tcp[i : i + 1], radii=0.01, labels=f"jaw {f['jaw'][i, 0]:.3f} m"))
        rec.log("world/gripper/path", rr.LineStrips3D([tcp[: i + 1]]))
        w, x, y, z = f["obj_quat"][i]
        rec.log(
            "world/object",
            rr.Boxes3D(
                centers=f["obj_pos"][i : i + 1],
                half_sizes=f["half"][i : i + 1],
                quaternions=[rr.Quaternion(xyzw=[x, y, z, w])],
            ),
        )
        rec.log("world/plate/path", rr.LineStrips3D([plate[: i + 1]]))
        g = f["grasp"][i]
        if np.all(np.isfinite(g)):
            d = [0.05 * np.cos(g[3]), 0.05 * np.sin(g[3]), 0.0]
            rec.log("world/grasp", rr.Arrows3D(vectors=[d], origins=[g[:3]]))
        rec.log("plot/tcp_z", rr.Scalars(f["tcp"][i, 2]))
        rec.log("plot/object_z", rr.Scalars(f["obj_pos"][i, 2]))
    data = stream.read(flush=True)
    rec.disconnect()
    if not data:
        raise RuntimeError("rerun produced an empty recording")
    return data
