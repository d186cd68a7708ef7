"""GraspARL-MJX: the move-and-grasp game in MJX (see README.md)."""

import contextlib
import sys

from .cpu import configure_cpu

configure_cpu()  # must run before jax creates its CPU backend

# mujoco.mjx prints the failed import of its optional Warp backend to stdout, which would
# corrupt the commands' JSON output; it goes to stderr instead.
with contextlib.redirect_stdout(sys.stderr):
    import mujoco.mjx  # noqa: F401,E402
