"""GraspARL-MJX: the move-and-grasp game in MJX (see README.md)."""

from .cpu import configure_cpu

configure_cpu()  # must run before jax creates its CPU backend
