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


# The few tests that take minutes start first, so that the two xdist workers (which take tests
# round-robin from the front of the queue) share them out instead of one worker finishing on a
# long test alone (durations of `make test`, docs/BENCHMARKS.md).
_SLOW_FIRST = (
    "test_four_devices_and_two_processes_match_one_device_of_the_same_total_batch",
    "test_killed_evaluation_resumes_to_the_same_summary",
    "test_killed_population_run_resumes_with_the_same_pool_and_rolls_back_non_finite_updates",
    "test_backends_agree_on_a_short_rollout",
    "test_a_run_on_the_native_cpu_physics_trains_all_phases_and_benches",
)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    rank = {name: i for i, name in enumerate(_SLOW_FIRST)}
    items.sort(key=lambda it: rank.get(it.originalname, len(rank)))
