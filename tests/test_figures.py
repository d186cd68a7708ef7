"""The learning-curve figure reads a run's metrics.jsonl: the monitor's test-pattern points or
the training episodes' success rate (episode-weighted over windows of iterations)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from jax_env import figures


def _run(tmp_path, monitor: bool):
    run = tmp_path / ("with" if monitor else "without")
    run.mkdir()
    lines = []
    for i in range(1, 11):
        lines.append({"phase": "train", "iteration": i, "env_steps": 100 * i, "wall_s": float(i),
                      "success_rate": [i / 10], "episodes": [float(i)]})
        if monitor and i % 5 == 0:
            lines.append({"event": "monitor", "phase": "train", "iteration": i, "env_steps": 100 * i,
                          "wall_s": float(i), "device": "cpu", "episodes": 4, "speed_ratio": [0.0, 0.5],
                          "test_success_rate": [0.2 * i / 5, 0.4 * i / 5], "by_pattern": {"arc": [0.1]}})
    (run / "metrics.jsonl").write_text("".join(json.dumps(x) + "\n" for x in lines))
    return run


def test_curves_read_test_points_or_training_windows(tmp_path):
    run = _run(tmp_path, monitor=True)
    test = figures.read_curve(run)
    assert test["env_steps"].tolist() == [500, 1000]
    np.testing.assert_allclose(test["success"], [0.3, 0.6])
    train = figures.read_curve(run, "train", window=4)
    assert train["env_steps"].tolist() == [400, 800, 1000]
    # episode-weighted: sum(i * i/10) / sum(i) over iterations 1-4, 5-8, 9-10
    np.testing.assert_allclose(train["success"], [3.0 / 10, 17.4 / 26, 18.1 / 19])
    bare = _run(tmp_path, monitor=False)
    with pytest.raises(ValueError, match="no monitor events"):
        figures.read_curve(bare)
    with pytest.raises(ValueError, match="metric"):
        figures.read_curve(bare, "loss")
    out = figures.curves_figure([("a", str(run)), ("b", str(bare))], tmp_path / "c.png", metric="train")
    assert out.stat().st_size > 10_000
