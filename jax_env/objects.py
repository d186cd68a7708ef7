"""The six YCB objects of the benchmark (SPEC §4), approximated by MJX-friendly primitives.

Sizes and masses follow the YCB object-set publication (Calli et al., 2015). Every object is
modelled in the object frame with its origin at the centre of its oriented bounding box (OBB);
`half` are the OBB half-extents that observations, rewards and baselines use.

The scene has one object body with seven geom slots (three boxes, one capsule and three
spheres, see `assets/scene.xml`); each object fills the slots it needs and parks the rest as 1 mm
geoms at its centre, where they never touch anything. Cylinders are not used because MJX cannot
collide a cylinder with a box (the plate and the finger pads). A can is a thin box for its flat
bottom and, for its side, a vertical capsule that the plate, the hand and the arm's links meet,
and a stack of three spheres of the can's radius spanning the capsule that only the finger pads
meet (their union is the capsule but for 1.1 mm scallops between the spheres). The pads do not
touch the capsule because MJX's capsule-box collider (`collision_convex._capsule_convex`) drops
the contact of a box as small as a pad whenever the capsule's axis lies beyond the pad's face, as
it does when a grasp closes off the can's centre; the fingers then closed through the can on MJX
while native MuJoCo held it (docs/results/cpu_s32/README.md). Sphere-box contacts are closest
points on both engines.

Grasp: a top-down parallel-jaw grasp, the tool centre point at `grasp_pos` (object frame) with
the fingers closing along the object-frame axis at angle `grasp_yaw` from +y.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

TINY = 0.0005  # half-size of a parked geom slot


@dataclasses.dataclass(frozen=True)
class Slot:
    size: tuple[float, ...]        # box: 3 half-sizes; capsule: (radius, half-length); sphere: (radius,)
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclasses.dataclass(frozen=True)
class YcbObject:
    name: str
    ycb_id: str
    half: tuple[float, float, float]     # OBB half-extents (m)
    mass: float                          # kg
    boxes: tuple[Slot, ...]              # up to 3 box slots
    capsule: Slot | None                 # optional vertical capsule slot
    grasp_pos: tuple[float, float, float]
    grasp_yaw: float
    grasp_width: float                   # jaw opening at the grasp (m)
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def inertia(self) -> np.ndarray:
        """Diagonal inertia of a solid box filling the OBB: a fair stand-in for each object."""
        a, b, c = (2 * h for h in self.half)
        m = self.mass
        return np.array([m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b)]) / 12.0


def _can(name: str, ycb_id: str, radius: float, height: float, mass: float) -> YcbObject:
    hz = height / 2
    cap_half_len = max(hz - radius - 0.0005, 0.001)
    return YcbObject(
        name=name, ycb_id=ycb_id, half=(radius, radius, hz), mass=mass,
        boxes=(Slot((0.7 * radius, 0.7 * radius, 0.004), (0.0, 0.0, -hz + 0.004)),),
        capsule=Slot((radius, cap_half_len), (0.0, 0.0, 0.0005)),
        # Fingers on the cylindrical part, the hand clear of the lid.
        grasp_pos=(0.0, 0.0, hz - 0.042), grasp_yaw=0.0, grasp_width=2 * radius,
    )


OBJECTS: tuple[YcbObject, ...] = (
    YcbObject(
        name="potted_meat_can", ycb_id="010", half=(0.0485, 0.025, 0.041), mass=0.370,
        boxes=(Slot((0.0485, 0.025, 0.041)),), capsule=None,
        grasp_pos=(0.0, 0.0, 0.041 - 0.03), grasp_yaw=0.0, grasp_width=0.05,
    ),
    YcbObject(
        name="rubiks_cube", ycb_id="077", half=(0.0285, 0.0285, 0.0285), mass=0.252,
        boxes=(Slot((0.0285, 0.0285, 0.0285)),), capsule=None,
        grasp_pos=(0.0, 0.0, 0.0285 - 0.02), grasp_yaw=0.0, grasp_width=0.057,
    ),
    _can("tomato_soup_can", "005", radius=0.033, height=0.101, mass=0.349),
    YcbObject(
        name="sugar_box", ycb_id="004", half=(0.0445, 0.019, 0.0875), mass=0.514,
        boxes=(Slot((0.0445, 0.019, 0.0875)),), capsule=None,
        grasp_pos=(0.0, 0.0, 0.0875 - 0.04), grasp_yaw=0.0, grasp_width=0.038,
    ),
    # Mustard bottle standing: body, shoulder and cap; grasped at the shoulder.
    YcbObject(
        name="mustard_bottle", ycb_id="006", half=(0.0475, 0.029, 0.095), mass=0.603,
        boxes=(
            Slot((0.0475, 0.029, 0.07), (0.0, 0.0, -0.025)),
            Slot((0.03, 0.022, 0.015), (0.0, 0.0, 0.06)),
            Slot((0.011, 0.011, 0.01), (0.0, 0.0, 0.085)),
        ),
        capsule=None, grasp_pos=(0.0, 0.0, 0.055), grasp_yaw=0.0, grasp_width=0.044,
        com=(0.0, 0.0, -0.02),
    ),
    # Power drill lying on its side: barrel along x, handle along y, battery at the handle's end.
    YcbObject(
        name="power_drill", ycb_id="035", half=(0.092, 0.0935, 0.0285), mass=0.895,
        boxes=(
            Slot((0.092, 0.026, 0.0285), (0.0, 0.0675, 0.0)),
            Slot((0.0175, 0.045, 0.0235), (0.02, -0.0035, -0.005)),
            Slot((0.045, 0.0245, 0.0285), (0.02, -0.069, 0.0)),
        ),
        capsule=None, grasp_pos=(0.02, 0.0, 0.0075), grasp_yaw=np.pi / 2, grasp_width=0.035,
        com=(0.01, 0.01, 0.0),
    ),
)

NAMES: tuple[str, ...] = tuple(o.name for o in OBJECTS)


def object_ids(names: Sequence[str] | str) -> list[int]:
    """Object indices for names ('all' or a list); unknown names are a clear error."""
    if names == "all" or names == ["all"]:
        return list(range(len(OBJECTS)))
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    out = []
    for n in names:
        if n not in NAMES:
            raise ValueError(f"unknown object {n!r}; choose from {', '.join(NAMES)} or 'all'")
        out.append(NAMES.index(n))
    return out


# The MjModel arrays that differ between objects and that MJX reads when stepping, swapped in per
# environment (MJX model batching). Besides the slots' geometry and the masses, the compiler
# derives some from them: the contact rows' regularisation (invweight0), subtree velocities
# (subtreemass), bounding radii. An array left out keeps the template object's value
# (`tests/test_backends.py` checks the list against what MJX reads).
MODEL_ARRAYS: tuple[str, ...] = (
    "geom_size", "geom_pos", "geom_rbound", "body_mass", "body_inertia", "body_ipos",
    "body_invweight0", "dof_invweight0", "body_subtreemass",
)


@dataclasses.dataclass(frozen=True)
class ObjectTables:
    """Per-object arrays, stacked over the six objects (leading axis = object id)."""
    # MODEL_ARRAYS of each compiled object model, stacked: name -> [K, ...] (MjModel's shape)
    model: dict[str, np.ndarray]
    half: np.ndarray          # [K, 3] OBB half extents
    grasp_pos: np.ndarray     # [K, 3]
    grasp_yaw: np.ndarray     # [K]
    grasp_width: np.ndarray   # [K]
    part_pos: np.ndarray      # [K, 3, 3] centres of the boxes R_b's "parts" region is made of
    part_half: np.ndarray     # [K, 3, 3] their half extents (-1: an unused slot, never entered)


def reward_parts(o: YcbObject) -> tuple[np.ndarray, np.ndarray]:
    """The boxes of env.r_box_region = "parts": an object made of boxes is the union of its boxes
    (the drill's L, the bottle's body, shoulder and cap), an object with a capsule its OBB (a can
    fills it but for the edges). Single-box objects are their OBB either way."""
    slots = [(s.pos, s.size) for s in o.boxes] if o.capsule is None else [((0.0, 0.0, 0.0), o.half)]
    pos = np.zeros((3, 3))
    half = -np.ones((3, 3))
    for k, (p, h) in enumerate(slots):
        pos[k], half[k] = p, h
    return pos, half


def pad_spheres(capsule: Slot | None) -> tuple[Slot, ...]:
    """What the finger pads meet of a vertical capsule: three spheres of its radius on its axis,
    at its centre and its segment's ends (the scene's `obj_sphere0-2`); none without one."""
    if capsule is None:
        return ()
    r, half_len = capsule.size
    x, y, z = capsule.pos
    return tuple(Slot((r,), (x, y, z + k * half_len)) for k in (-1, 0, 1))


def _fill(geom, slot: Slot | None, parked: list[float]) -> None:
    """Sets a geom slot to `slot` (size padded to MuJoCo's three numbers), or parks it."""
    if slot is None:
        geom.size, geom.pos = parked, [0.0, 0.0, 0.0]
    else:
        geom.size, geom.pos = [*slot.size, 0.0, 0.0][:3], list(slot.pos)


def compile_object_models(xml_path) -> list:
    """One compiled MjModel per object: the scene with the object's slots filled.

    Compiling (rather than editing arrays of one model) keeps MuJoCo's derived quantities right:
    bounding volumes used by the native collision mid-phase, inertia frames, invweights.
    """
    import mujoco

    models = []
    for obj in OBJECTS:
        spec = mujoco.MjSpec.from_file(str(xml_path))
        for i in range(3):
            _fill(spec.geom(f"obj_box{i}"), obj.boxes[i] if i < len(obj.boxes) else None, [TINY] * 3)
        _fill(spec.geom("obj_cap"), obj.capsule, [TINY, TINY, 0.0])
        spheres = pad_spheres(obj.capsule)
        for i in range(3):
            _fill(spec.geom(f"obj_sphere{i}"), spheres[i] if i < len(spheres) else None, [TINY, 0.0, 0.0])
        body = spec.body("object")
        body.mass = obj.mass
        body.inertia = list(obj.inertia())
        body.ipos = list(obj.com)
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        models.append(spec.compile())
    return models


def build_tables(models: Sequence) -> ObjectTables:
    """Stacks the per-object model arrays that differ between objects (for MJX model batching)."""
    parts = [reward_parts(o) for o in OBJECTS]
    return ObjectTables(
        model={name: np.stack([getattr(m, name) for m in models]) for name in MODEL_ARRAYS},
        half=np.array([o.half for o in OBJECTS]),
        grasp_pos=np.array([o.grasp_pos for o in OBJECTS]),
        grasp_yaw=np.array([o.grasp_yaw for o in OBJECTS]),
        grasp_width=np.array([o.grasp_width for o in OBJECTS]),
        part_pos=np.array([pos for pos, _ in parts]),
        part_half=np.array([half for _, half in parts]),
    )
