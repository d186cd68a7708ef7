"""Session 52 (issue 3): how many object-plate contacts MJX keeps at the contact cap.

Each object is settled on a still plate by native MuJoCo (300 physics steps, the robot held at
home), then the same state goes through `mjx.forward` at caps 6 and 16. The contacts between the
object's geoms and the plate are listed per geom with their depths; a box resting flat has four
(one per corner), so the drill's three boxes need twelve.

usage: .venv/bin/python docs/results/cpu_s52/contacts.py [OBJECTS]   (default: all)
"""
from __future__ import annotations

import contextlib
import sys

from jax_env.cpu import configure_cpu

configure_cpu()
with contextlib.redirect_stdout(sys.stderr):  # MJX prints its optional Warp backend's failed import to stdout
    import mujoco
    from mujoco import mjx

import jax  # noqa: E402
import numpy as np  # noqa: E402

from jax_env import objects  # noqa: E402
from jax_env.env import Env  # noqa: E402

SETTLE_STEPS = 300


def plate_contacts(m: mujoco.MjModel, geom1: np.ndarray, geom2: np.ndarray, dist: np.ndarray) -> dict:
    """Per object geom: the depths (mm, positive = penetrating) of its contacts with the plate."""
    plate = m.geom("plate").id
    out: dict[str, list[float]] = {}
    for g1, g2, d in zip(geom1, geom2, dist):
        if d > 0 or plate not in (g1, g2):  # MJX parks unused slots at a positive distance
            continue
        other = int(g2 if g1 == plate else g1)
        out.setdefault(m.geom(other).name, []).append(round(-1e3 * float(d), 3))
    return out


def main(names: str) -> None:
    env = Env(backend="native")
    lay = env.layout
    q_home = np.asarray(env.statics.q_home)
    cap_id = mujoco.mj_name2id(env.model, mujoco.mjtObj.mjOBJ_NUMERIC, "max_contact_points")
    forward = jax.jit(mjx.forward)
    for k in objects.object_ids(names):
        m = env.object_models[k]
        d = mujoco.MjData(m)
        d.qpos[lay.arm_q] = q_home
        d.ctrl[lay.arm_u] = q_home
        d.qpos[lay.obj_pos.start + 2] = lay.plate_top + env.tables.half[k][2] + 0.0005
        mujoco.mj_forward(m, d)
        for _ in range(SETTLE_STEPS):
            mujoco.mj_step(m, d)
        name = objects.OBJECTS[k].name
        native = plate_contacts(m, d.contact.geom1, d.contact.geom2, d.contact.dist)
        print(f"{name}: native {sum(map(len, native.values()))} plate contacts {native}")
        for cap in (6, 16):
            m.numeric_data[m.numeric_adr[cap_id]] = cap  # MJX sizes its contact arrays from it
            dx = mjx.make_data(m).replace(qpos=d.qpos, qvel=d.qvel, ctrl=d.ctrl)
            out = forward(mjx.put_model(m), dx)
            c = out._impl.contact if hasattr(out, "_impl") else out.contact  # mujoco-mjx 3.3 moved it
            got = plate_contacts(m, np.asarray(c.geom1), np.asarray(c.geom2), np.asarray(c.dist))
            print(f"  MJX cap {cap}: {sum(map(len, got.values()))} {got}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "all")
