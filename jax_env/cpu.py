"""CPU settings for JAX, applied before jax initialises its CPU client.

jaxlib 0.7-0.10 emits CPU code whose cost grows exponentially with the depth of MuJoCo's body
tree unless XLA's fusion emitters are off (an arm scene: 25 -> 15,000+ physics steps/s on 2
cores). jaxlib 0.11 no longer knows the flag and aborts on it, so it is set only where it exists.
"""

import os
from importlib import metadata

FLAG = "--xla_cpu_use_fusion_emitters=false"


def _flag_known() -> bool:
    try:
        major, minor = (int(x) for x in metadata.version("jaxlib").split(".")[:2])
    except (metadata.PackageNotFoundError, ValueError):
        return False
    return (0, 7) <= (major, minor) < (0, 11)


def configure_cpu() -> None:
    flags = os.environ.get("XLA_FLAGS", "")
    if FLAG not in flags and _flag_known():
        os.environ["XLA_FLAGS"] = (flags + " " + FLAG).strip()
