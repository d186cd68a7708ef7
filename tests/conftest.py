"""Shared fixtures. Environments are expensive to build (object models, jit), so they are
built once per session; tests run on the native MuJoCo CPU path unless they say otherwise."""

from __future__ import annotations

import pytest

import jax_env  # noqa: F401  (sets the CPU XLA flags before jax initialises)
from jax_env.config import EnvConfig
from jax_env.env import Env


@pytest.fixture(scope="session")
def native_env() -> Env:
    return Env(EnvConfig(), backend="native")


@pytest.fixture(scope="session")
def cfg() -> EnvConfig:
    return EnvConfig()
