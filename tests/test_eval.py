"""`grasparl eval`: an RL policy and a baseline on the same episodes, a killed evaluation resumed
to the same summary, the outputs (results.csv, summary.json, figures, report)."""

from __future__ import annotations

import csv
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import jax
import numpy as np
import pytest
from safetensors.numpy import save_file

from jax_env import game, learner
from jax_env.config import EnvConfig
from jax_env.learner import LearnerConfig
from jax_env.trainer import POLICY_PREFIXES, flatten, from_map, to_map

ROOT = pathlib.Path(__file__).resolve().parents[1]
GRASPARL = [sys.executable, "-m", "jax_env.cli"]
# two patterns, two speed intervals, two objects, one episode each: 8 episodes per unit
PROTOCOL = ["--patterns", "arc,oval", "--speed-ratios", "0.2,0.5", "--objects", "rubiks_cube,sugar_box",
            "--seeds", "1", "--episodes", "1", "--backend", "native", "--quiet"]


def _policy(path: pathlib.Path, seed: int = 3) -> pathlib.Path:
    """An untrained robot policy file as training writes it (params + observation statistics,
    the learner config in the metadata)."""
    cfg = {"network": "lstm", "lstm_units": 16, "hidden": [32]}
    st = learner.init(jax.random.key(seed), LearnerConfig.from_dict(cfg), game.OBS_ROBOT, 5)
    flat = from_map(to_map(jax.device_get(flatten(st)), POLICY_PREFIXES))  # the file dtypes (F32, I32)
    save_file(flat, str(path), metadata={"learner": json.dumps(cfg), "agent": "robot"})
    return path


def _eval(out: pathlib.Path, policy: pathlib.Path, *extra: str, **kw):
    args = ["eval", "--methods", "ukf_cp,untrained", "--policy", f"untrained={policy}", *PROTOCOL,
            "--out", str(out), *extra]
    return subprocess.Popen(GRASPARL + args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def test_killed_evaluation_resumes_to_the_same_summary(tmp_path):
    pol = _policy(tmp_path / "untrained.safetensors")
    full = tmp_path / "full"
    p = _eval(full, pol, "--json")
    out, err = p.communicate(timeout=900)
    assert p.returncode == 0, err
    summary = json.loads(out)
    assert summary == json.loads((full / "summary.json").read_text())
    for f in ("results.csv", "sr_ael.svg", "sr_ael.png", "report.html", "protocol.json"):
        assert (full / f).is_file(), f
    rows = list(csv.DictReader((full / "results.csv").open()))
    assert len(rows) == 2 * 2 * 2 * 2  # methods × patterns × intervals × objects
    assert {r["method"] for r in rows} == {"ukf_cp", "untrained"}
    assert {(r["speed_lo"], r["speed_hi"]) for r in rows} == {("0.1", "0.2"), ("0.4", "0.5")}
    # the baseline grasps; an untrained policy does not
    assert summary["methods"]["ukf_cp"]["sr"] >= 0.5
    assert summary["methods"]["untrained"]["sr"] == 0.0
    assert summary["methods"]["untrained"]["ael"] == 300.0
    html = (full / "report.html").read_text()
    assert "sr_ael.svg" in html and "untrained" in html and "--resume" not in html
    # each unit records where and how fast it ran; the report's throughput table sums them
    timings = [json.loads(u.read_text()) for u in sorted((full / "units").glob("*.json"))]
    assert len(timings) == 4 and all(t["episodes"] == 4 and t["seconds"] > 0 and t["device"] for t in timings)
    # and on which physics, defaults included (the protocol holds only --env overrides)
    assert {t["physics"] for t in timings} == {EnvConfig().physics}
    for m in ("ukf_cp", "untrained"):
        assert re.search(rf"<tr><td>{m}</td><td>[^<]+</td><td>2</td><td>8</td>", html), m

    # kill -9 once the first unit is on disk, then resume
    part = tmp_path / "part"
    p = _eval(part, pol)
    deadline = time.time() + 600
    while time.time() < deadline and p.poll() is None and not list((part / "units").glob("*.csv")):
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=60)
    done = sorted(f.name for f in (part / "units").glob("*.csv"))
    assert 1 <= len(done) < 4 and not (part / "summary.json").exists()
    # the same folder without --resume is refused (nothing is overwritten)
    again = _eval(part, pol)
    _, err = again.communicate(timeout=300)
    assert again.returncode != 0 and "--resume" in err
    # the resumed run needs only its folder: protocol.json holds the rest (the defaults of the
    # command line, other methods and --seeds 3, are not consulted)
    r = subprocess.Popen(GRASPARL + ["eval", "--out", str(part), "--resume", "--json"], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = r.communicate(timeout=900)
    assert r.returncode == 0, err
    assert json.loads(out) == summary
    assert (part / "results.csv").read_text() == (full / "results.csv").read_text()
    # the units finished before the kill keep their timings in the resumed run's report
    html = (part / "report.html").read_text()
    for m in ("ukf_cp", "untrained"):
        assert re.search(rf"<tr><td>{m}</td><td>[^<]+</td><td>2</td><td>8</td>", html), m

    # units copied into a new evaluation are reused only where the same policy acts: another
    # file under the method's name is refused, naming the unit (the baseline's units pass)
    copied = tmp_path / "copied"
    shutil.copytree(full / "units", copied / "units")
    other = _policy(tmp_path / "other.safetensors", seed=4)
    p = _eval(copied, other)
    _, err = p.communicate(timeout=300)
    assert p.returncode != 0 and "untrained.seed0.arc.csv" in err and "another untrained" in err, err
    # --redo-stale (what `grasparl demo` passes) evaluates those units again and keeps the others
    ukf = (copied / "units" / "ukf_cp.seed0.arc.json").read_text()
    p = _eval(copied, other, "--resume", "--redo-stale", "--json")
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    assert err.count("evaluating it again") == 2, err
    assert (copied / "units" / "ukf_cp.seed0.arc.json").read_text() == ukf
    assert json.loads(out)["methods"]["ukf_cp"] == summary["methods"]["ukf_cp"]
    # a unit of another default physics (the solver was 6 / 8 until session 39) is not reused
    unit = copied / "units" / "ukf_cp.seed0.arc.json"
    old = EnvConfig().physics.replace("solver_iterations=4", "solver_iterations=6")
    unit.write_text(json.dumps(json.loads(ukf) | {"physics": old}))
    p = _eval(copied, other, "--resume")
    _, err = p.communicate(timeout=300)
    assert p.returncode != 0 and "ukf_cp.seed0.arc.csv" in err and "other physics" in err, err
    # nor one written before units recorded their physics (session 39): the defaults changed since
    unit.write_text(json.dumps({k: v for k, v in json.loads(ukf).items() if k != "physics"}))
    p = _eval(copied, other, "--resume")
    _, err = p.communicate(timeout=300)
    assert p.returncode != 0 and "ukf_cp.seed0.arc.csv" in err and "records no physics" in err, err


def test_eval_rejects_bad_arguments(tmp_path):
    for args, msg in [(["--methods", "nosuch"], "no policy"),
                      (["--methods", "ukf_cp", "--speed-ratios", "0.5:0.2"], "upper end"),
                      (["--methods", "ukf_cp", "--obs", "visual"], "state mode"),
                      (["--methods", "ukf_cp", "--policy", "x=missing.safetensors"], "does not exist"),
                      # the backend's refusals come before the run folder is written
                      (["--methods", "ukf_cp", "--env", "max_contacts=-1"], "max_contacts"),
                      (["--methods", "ukf_cp", "--patterns", "zigzag"], "unknown pattern"),
                      (["--methods", "ukf_cp", "--objects", "teapot"], "unknown object")]:
        r = subprocess.run(GRASPARL + ["eval", *args, "--out", str(tmp_path / "e")], cwd=ROOT, capture_output=True,
                           text=True, timeout=300, env={**os.environ})
        assert r.returncode != 0 and msg in r.stderr, (args, r.stderr)
        assert not (tmp_path / "e").exists(), args  # a refused evaluation leaves nothing behind


def test_record_writes_a_rerun_file_of_one_episode(tmp_path):
    out = tmp_path / "ukf.rrd"
    r = subprocess.run(GRASPARL + ["record", "--method", "ukf_cp", "--pattern", "line", "--speed-ratio", "0.2",
                                   "--object", "rubiks_cube", "--backend", "native", "--out", str(out)],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "success after" in r.stdout and out.read_bytes()[:4] == b"RRF2"
    pol = _policy(tmp_path / "untrained.safetensors")
    out = tmp_path / "policy.rrd"
    r = subprocess.run(GRASPARL + ["record", "--method", "untrained", "--policy", str(pol), "--pattern", "arc",
                                   "--backend", "native", "--out", str(out)],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "failure after 300 steps" in r.stdout and out.read_bytes()[:4] == b"RRF2"
    # the baseline aims at a grasp, the policy at none: only the first recording has the arrow
    assert "/world/grasp" in _rrd_entities(tmp_path / "ukf.rrd")
    assert _rrd_entities(out) == {"/world", "/title", "/world/gripper", "/world/gripper/path", "/world/object",
                                  "/world/plate/path", "/plot/tcp_z", "/plot/object_z"}


def _rrd_entities(path) -> set[str]:
    """The entity paths of a recording, read back by rerun's own CLI (it also verifies the file)."""
    rerun = pathlib.Path(sys.executable).parent / "rerun"
    v = subprocess.run([str(rerun), "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120)
    assert v.returncode == 0, v.stderr
    p = subprocess.run([str(rerun), "rrd", "print", str(path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return set(re.findall(r"(/(?:world|plot|title)[a-z_/]*)", p.stdout))


def test_record_writer_checks_frames_and_writes_atomically(tmp_path, monkeypatch):
    from jax_env.record import write_rrd
    n = 4
    frames = dict(tcp=np.zeros((n, 3)), jaw=np.full(n, 0.08), obj_pos=np.zeros((n, 3)),
                  obj_quat=np.tile([1.0, 0, 0, 0], (n, 1)), half=np.full((n, 3), 0.03), plate=np.zeros((n, 3)),
                  grasp=np.full((n, 4), np.nan))
    out = tmp_path / "a" / "ep.rrd"
    write_rrd(out, "t", frames)
    assert out.read_bytes()[:4] == b"RRF2" and os.listdir(out.parent) == ["ep.rrd"]
    with pytest.raises(ValueError, match="'jaw' has 3 rows"):
        write_rrd(tmp_path / "b.rrd", "t", {**frames, "jaw": np.zeros(3)})
    with pytest.raises(ValueError, match="unknown frame fields"):
        write_rrd(tmp_path / "b.rrd", "t", {**frames, "speed": np.zeros(n)})
    assert not (tmp_path / "b.rrd").exists()

    # a write that fails half-way (the new file written beside it, not yet renamed into place)
    # leaves the old file as it was and no temporary file
    def broken(src, dst):
        assert pathlib.Path(src).stat().st_size > 100
        raise OSError("disk full")
    monkeypatch.setattr(os, "replace", broken)
    with pytest.raises(OSError, match="disk full"):
        write_rrd(out, "t", frames)
    assert out.read_bytes()[:4] == b"RRF2" and len(out.read_bytes()) > 100 and os.listdir(out.parent) == ["ep.rrd"]
