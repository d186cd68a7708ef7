"""The `grasparl` command (Rust, clap) end to end through its Python bridge."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

GRASPARL = shutil.which("grasparl") or str(__import__("pathlib").Path(sys.executable).parent / "grasparl")


def run(*args: str, timeout: int = 600) -> subprocess.CompletedProcess:
    return subprocess.run([GRASPARL, *args], capture_output=True, text=True, timeout=timeout)


def test_bench_env_prints_figures_as_json():
    p = run("bench", "env", "--batch", "8,16", "--steps", "5", "--backend", "native", "--reference", "--json")
    assert p.returncode == 0, p.stderr
    rows = json.loads(p.stdout)
    assert [r["batch"] for r in rows] == [8, 16]
    for r in rows:
        assert r["control_steps_per_s"] > 0 and r["physics_steps_per_s"] == pytest.approx(10 * r["control_steps_per_s"])
        assert 0 < r["ratio_to_reference"] < 5
        assert r["solver"] == [4, 4]  # the config defaults
    # --solver times another setting of the same model
    p = run("bench", "env", "--batch", "8", "--steps", "5", "--backend", "native", "--solver", "3,5", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)[0]["solver"] == [3, 5]
    assert rows[0]["max_contacts"] == 6  # the config default: the 6 nearest per friction dimension
    # --max-contacts reaches the environment's config (MJX reads it; native MuJoCo steps as before)
    p = run("bench", "env", "--batch", "8", "--steps", "5", "--backend", "native", "--max-contacts", "0", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)[0]["max_contacts"] == 0


def test_env_check_reports_each_object():
    p = run("env-check", "--patterns", "still", "--objects", "rubiks_cube,power_drill", "--json")
    assert p.returncode == 0, p.stdout + p.stderr
    rows = json.loads(p.stdout)
    assert [r["object"] for r in rows] == ["rubiks_cube", "power_drill"]
    assert all(r["success"] and 0 < r["steps"] < 300 for r in rows)


@pytest.mark.parametrize("args, message", [
    (("env-check", "--objects", "teapot"), "unknown object 'teapot'"),
    (("env-check", "--speed-ratio", "2"), "--speed-ratio must lie in [0, 1]"),
    (("env-check", "--patterns", "zigzag"), "unknown pattern(s) ['zigzag']"),
    (("bench", "env", "--batch", "0"), "positive batch sizes"),
    (("bench", "env", "--solver", "0,5"), "--solver ITER,LS: two numbers, each in [1, 100]"),
    (("bench", "env", "--solver", "6"), "--solver ITER,LS: two numbers, each in [1, 100]"),
    (("bench", "env", "--backend", "native", "--max-contacts", "5000"), "env.max_contacts must be in [0, 1000]"),
    (("eval", "--methods", "ukf_cp", "--env", "max_contact=16", "--out", "/nonexistent/grasparl-eval"),
     "unknown env config key(s): max_contact"),
])
def test_bad_input_gives_a_clear_error(args, message):
    p = run(*args)
    assert p.returncode == 2
    assert message in p.stderr


def test_unknown_flag_is_rejected_by_clap():
    p = run("bench", "env", "--bogus")
    assert p.returncode == 2 and "--bogus" in p.stderr
