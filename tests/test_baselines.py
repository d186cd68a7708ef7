"""Classical baselines through the `grasparl baseline` command (Rust controllers, batched game)."""

from __future__ import annotations

import json

import pytest

from test_cli import run


@pytest.mark.parametrize("pattern, ratio", [("still", "0"), ("line", "0.2")])
def test_ukf_cp_grasps_every_object_nine_times_in_ten(pattern, ratio):
    p = run("baseline", "ukf-cp", "--pattern", pattern, "--speed-ratio", ratio, "--object", "all",
            "--episodes", "10", "--backend", "native", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    per = {r["object"]: r for r in out["per_object"]}
    assert len(per) == 6
    weak = {o: r["sr"] for o, r in per.items() if r["sr"] < 0.9}
    assert not weak, f"UKF+CP below 9/10 on {pattern}: {weak}"
    assert out["ael"] < 150


@pytest.mark.parametrize("pattern, ratio", [("still", "0"), ("line", "0.2")])
def test_dgrma_grasps_from_still_and_slow_plates(pattern, ratio, tmp_path):
    p = run("baseline", "dgrma", "--pattern", pattern, "--speed-ratio", ratio, "--object", "all",
            "--episodes", "10", "--backend", "native", "--cache", str(tmp_path), "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    weak = {r["object"]: r["sr"] for r in out["per_object"] if r["sr"] < 0.9}
    assert not weak, f"DGRMA below 9/10 on {pattern}: {weak}"
    assert (tmp_path / "grasp_db.json").is_file() and (tmp_path / "reachability.json").is_file()


def test_baseline_config_errors_name_the_file_and_key(tmp_path):
    cfg = tmp_path / "gains.toml"
    cfg.write_text("[ukf_cp]\nkp = 2.0\nk_p = 1.0\n")
    p = run("baseline", "ukf-cp", "--config", str(cfg), "--episodes", "1")
    assert p.returncode == 2
    assert "gains.toml" in p.stderr and "k_p" in p.stderr


def test_baseline_rejects_unknown_objects_and_patterns():
    p = run("baseline", "ukf-cp", "--object", "teapot", "--episodes", "1")
    assert p.returncode == 2 and "unknown object" in p.stderr
    p = run("baseline", "ukf-cp", "--pattern", "zigzag", "--episodes", "1")
    assert p.returncode == 2 and "unknown pattern" in p.stderr
