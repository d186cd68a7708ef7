"""DGRMA's LSTM predictor: the numpy reference forward (what Rust computes) equals the flax model,
and the shipped weights beat nothing worse than a constant-velocity guess by much."""

from __future__ import annotations

import json
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from safetensors.numpy import load_file

from jax_env import predictor

ROOT = pathlib.Path(__file__).parent.parent
MODELS = ROOT / "baselines" / "models"
FIXTURE = pathlib.Path(__file__).parent / "fixtures" / "lstm_cases.json"


def _unflatten(t: dict[str, np.ndarray]) -> dict:
    out: dict = {}
    for k, v in t.items():
        d = out
        *path, leaf = k.split("/")
        for p in path:
            d = d.setdefault(p, {})
        d[leaf] = jnp.asarray(v)
    return out


def test_numpy_forward_is_the_flax_model_and_the_rust_fixture_is_current():
    t = load_file(MODELS / "predictor.safetensors")
    model = predictor.Predictor()
    cases = json.loads(FIXTURE.read_text())
    for c in cases:
        x = np.asarray(c["x"], np.float32)
        y_flax = np.asarray(model.apply({"params": _unflatten(t)}, jnp.asarray(x)))
        np.testing.assert_allclose(predictor.forward_numpy(t, x), y_flax, atol=1e-5)
        np.testing.assert_allclose(c["y"], y_flax, atol=1e-5)


def test_shipped_predictor_index():
    idx = json.loads((MODELS / "predictor.json").read_text())
    assert idx["trained_on"] == ["line", "sine", "circle"]
    assert idx["history"] == 5 and idx["horizons"] == [1.0, 2.0] and idx["units"] == 100
    m = idx["metrics"]
    assert m["val_error_1s_m"] < 0.02 and m["val_error_2s_m"] < 0.05


def test_windows_targets_are_the_future_displacement():
    # a straight line at 2 cm/s along x: every target is (2 cm, 4 cm) ahead
    t = jnp.arange(300) * 0.05
    poses = jnp.stack([0.3 + 0.02 * t, jnp.zeros_like(t), jnp.zeros_like(t)], 1)
    x, y = predictor.windows(poses)
    np.testing.assert_allclose(np.asarray(y[:, 0]) / predictor.POS_SCALE, 0.02, atol=1e-6)
    np.testing.assert_allclose(np.asarray(y[:, 3]) / predictor.POS_SCALE, 0.04, atol=1e-6)
    np.testing.assert_allclose(np.asarray(x[:, -1]), 0.0, atol=1e-7)
