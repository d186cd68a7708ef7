"""CPU settings for JAX, applied before jax initialises its CPU client.

jaxlib >= 0.7 emits CPU code whose cost grows exponentially with the depth of MuJoCo's body tree
unless XLA's fusion emitters are off (an arm scene: 25 -> 15,000+ physics steps/s on 2 cores).
"""

import os

FLAG = "--xla_cpu_use_fusion_emitters=false"


def configure_cpu() -> None:
    flags = os.environ.get("XLA_FLAGS", "")
    if FLAG not in flags:
        os.environ["XLA_FLAGS"] = (flags + " " + FLAG).strip()
