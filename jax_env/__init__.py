"""GraspARL-MJX: the move-and-grasp game in MJX (see README.md).

Importing the package is light (no jax, no MuJoCo): the `grasparl` command's entry point lives
here, and its argument errors should answer at once. The CLI imports `mujoco.mjx` itself, with
its stdout message sent to stderr (`orchestrator/src/bridge.rs`).
"""

from .cpu import configure_cpu

configure_cpu()  # must run before jax creates its CPU backend
