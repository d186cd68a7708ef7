"""Shared fixtures. Environments are expensive to build (object models, jit), so they are
built once per session; tests run on the native MuJoCo CPU path unless they say otherwise."""

from __future__ import annotations

import os
import tempfile

import jax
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
