"""Shared fixtures. Environments are expensive to build (object models, jit), so they are
built once per session; tests run on the native MuJoCo CPU path unless they say otherwise."""

from __future__ import annotations

import os
import tempfile

# The tests compile far more than they run: XLA's CPU backend at optimisation level 0 compiles
# the MJX programs about a third faster (a 61 s test took 40 s). Every number a test compares
# is computed under the same flag; the CLI subprocesses inherit it.
if "--xla_backend_optimization_level" not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_backend_optimization_level=0").strip()

import jax  # noqa: E402
import pytest

import jax_env  # noqa: F401  (sets the CPU XLA flags before jax initialises)

# Tests build many environments whose jitted steps lower to the same programs; a persistent
# compilation cache for the session compiles each once (also in the CLI subprocesses).
_CACHE = os.environ.setdefault("GRASPARL_JAX_CACHE", tempfile.mkdtemp(prefix="grasparl-jax-cache-"))
jax.config.update("jax_compilation_cache_dir", _CACHE)
jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
from jax_env.config import EnvConfig
from jax_env.env import Env


@pytest.fixture(scope="session")
def native_env() -> Env:
    return Env(EnvConfig(), backend="native")


@pytest.fixture(scope="session")
def cfg() -> EnvConfig:
    return EnvConfig()

