"""Training (`grasparl train`, Rust loop over `jax_env.trainer.Trainer`): config errors name file
and line; a run killed with SIGKILL resumes from its last checkpoint with the same pool; a
non-finite update rolls back; parameter maps round-trip; the finetuning mover perturbations."""

from __future__ import annotations

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jax_env import learner, selfplay
from jax_env.config import EnvConfig
from jax_env.trainer import check_config, flatten, from_map, to_map, unflatten

ROOT = pathlib.Path(__file__).resolve().parents[1]
GRASPARL = [sys.executable, "-m", "jax_env.cli"]


def _run(args, **kw):
    return subprocess.run(GRASPARL + args, capture_output=True, text=True, cwd=ROOT, timeout=600, **kw)


@pytest.mark.parametrize("text, expect", [
    ("[run]\nseed = 1\nbatchsize = 4\n", ["bad.toml", "line 3", "batchsize"]),
    ("[run]\nseed = 1\n[schedule]\nmover_gamma = 1.5\n", ["line 4", "schedule.mover_gamma"]),
    ("[run]\nseed = 1\n[env]\nmax_step = 300\n", ["line 4", "env.max_step", "unknown key"]),
    ("[robot]\nalgo = \"sac\"\n", ["line 2", "robot.algo", "ppo"]),
    # the schedule sets both agents' rates every iteration: one in an agent's table would do nothing
    ("[run]\nseed = 1\n[mover]\nlearning_rate = 1e-3\n", ["line 4", "mover.learning_rate", "mover_learning_rate"]),
    ("[schedule]\nmover_learning_rate = 2.0\n", ["line 2", "schedule.mover_learning_rate", "(0, 1)"]),
    # finetuning may pay other rewards, never change the physics the selected robot learnt in
    ("[run]\nseed = 1\n[finetune.env]\nsubsteps = 5\n", ["line 4", "finetune.env.substeps", "not a reward key"]),
    ("[finetune.env]\ncollision_rule = \"no\"\n", ["line 2", "finetune.env.collision_rule", "open_pads"]),
])
def test_config_errors_name_the_file_and_line(tmp_path, text, expect):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(text)
    r = _run(["train", "--config", str(cfg), "--out", str(tmp_path / "run")])
    assert r.returncode != 0
    for e in expect:
        assert e in r.stderr, r.stderr
    assert not (tmp_path / "run" / "state.json").exists()


def test_a_variants_error_names_the_file_that_set_the_key(tmp_path):
    (tmp_path / "base.toml").write_text("[run]\nseed = 1\n\n[env]\nmax_step = 300\n")
    cfg = tmp_path / "variant.toml"
    cfg.write_text('extends = "base.toml"\n\n[env]\nreward = "vanilla"\n')
    r = _run(["train", "--config", str(cfg), "--out", str(tmp_path / "run")])
    assert r.returncode != 0
    assert "base.toml, line 5" in r.stderr and "env.max_step" in r.stderr, r.stderr


def test_check_config_reports_python_tables():
    assert json.loads(check_config(json.dumps({"env": {"reward": "ogar"}}))) == []
    p = json.loads(check_config(json.dumps({"mover": {"epochs": 0}})))
    assert p and p[0]["table"] == "mover"


def test_parameter_maps_round_trip():
    cfg = learner.LearnerConfig(hidden=(8,), lstm_units=4)
    st = learner.init(jax.random.key(0), cfg, 5, 3)
    st2 = learner.init(jax.random.key(1), cfg, 5, 3)
    flat = from_map(to_map(jax.device_get(flatten(st))))
    assert {"step", "params/pi_out/kernel", "norm/mean"} <= set(flat) and any(k.startswith("opt/") for k in flat)
    back = unflatten(st2, flat)
    for a, b in zip(jax.tree.leaves(flatten(back)), jax.tree.leaves(flatten(st))):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    # a policy map (parameters and observation statistics) leaves the optimiser state alone
    pol = from_map(to_map(jax.device_get(flatten(st)), ("params/", "norm/")))
    assert not any(k.startswith("opt/") for k in pol)
    with pytest.raises(ValueError, match="shape"):
        unflatten(st2, {**flat, "params/pi_out/bias": np.zeros(3, np.float32)})
    with pytest.raises(ValueError, match="unexpected"):
        unflatten(st2, {**flat, "params/extra": np.zeros(1, np.float32)})


def test_mover_perturbation_delays_holds_and_repeats():
    B, D = 3, 4
    a = selfplay.init_augment(B, 2, D, 3, 3)
    obs = lambda t: jnp.full((B, 2), float(t))
    a = _perceive_fixed(a, obs(0), jnp.ones(B, bool), delay=[0, 2, 1], hold=[1, 1, 2])
    seen = [np.asarray(a.seen[:, 0])]
    for t in range(1, 6):
        a = a.replace(t=a.t + 1)
        a = selfplay._perceive(a, obs(t), jnp.zeros(B, bool), jax.random.key(t))
        seen.append(np.asarray(a.seen[:, 0]))
    seen = np.stack(seen)  # [t, slot]
    np.testing.assert_array_equal(seen[:, 0], [0, 1, 2, 3, 4, 5])        # no delay
    np.testing.assert_array_equal(seen[:, 1], [0, 0, 0, 1, 2, 3])        # 2 steps old (first obs before)
    np.testing.assert_array_equal(seen[:, 2], [0, 0, 1, 1, 3, 3])        # 1 step old, refreshed every 2


def _perceive_fixed(a, obs, start, delay, hold):
    a = selfplay._perceive(a, obs, start, jax.random.key(0))
    a = a.replace(delay=jnp.asarray(delay), hold=jnp.asarray(hold))
    buf = jnp.broadcast_to(obs[:, None, :], a.buf.shape)
    return a.replace(buf=buf, seen=obs)


def _state(run: pathlib.Path):
    try:
        return json.loads((run / "state.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None


def test_killed_population_run_resumes_with_the_same_pool_and_rolls_back_non_finite_updates(tmp_path):
    """Two robot seeds share one pool (`--population 2`); SIGKILL mid-way, `--resume`. On the
    native physics (the bookkeeping under test is the same for both backends, and MJX's
    compilation would make this the slowest test by minutes). Half the training environments play
    pool movers (`run.pool_share`), so the resumed run reloads its training-phase opponents too."""
    text = (ROOT / "configs" / "smoke.toml").read_text().replace("train_env_steps = 256", "train_env_steps = 640")
    text = text.replace("[run]\n", "[run]\nbackend = \"native\"\npool_share = 0.5\n", 1)
    cfg = tmp_path / "smoke.toml"
    cfg.write_text(text)
    run = tmp_path / "run"
    env = {**os.environ, "GRASPARL_INJECT_NAN_AT": "1", "GRASPARL_JAX_CACHE": str(tmp_path / "jax_cache")}
    p = subprocess.Popen(GRASPARL + ["train", "--config", str(cfg), "--out", str(run), "--population", "2", "--quiet"], cwd=ROOT, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    killed_at = None
    deadline = time.time() + 500
    while time.time() < deadline and p.poll() is None:
        st = _state(run)
        if st and st["phase"] == "train" and st["iteration"] >= 6:
            p.send_signal(signal.SIGKILL)
            killed_at = st
            break
        time.sleep(0.02)
    out, err = p.communicate(timeout=60)
    assert killed_at is not None, f"run ended before the kill: {out}\n{err}"
    committed = _state(run)
    assert committed["phase"] == "train" and committed["iteration"] >= 6
    pool_at_kill = committed["pools"][0]
    assert pool_at_kill["members"], "snapshots every 2 iterations"
    assert all(o in [m["id"] for m in pool_at_kill["members"]] for o in committed["opponents"])
    # the rollback happened before the kill: metrics say so, and iteration 1 was redone
    events = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    assert any(e.get("event") == "rollback" and e["at_iteration"] == 1 for e in events)
    assert committed["rollbacks"] == 1

    # resume to the end of training; then a selection stopped part-way by --max-minutes keeps the
    # scores of the candidates it has scored. Here those are a made-up score of candidate 0 that no
    # candidate can reach: the resumed selection keeping it shows that it went on from candidate 1.
    r = _run(["train", "--out", str(run), "--resume", "--stop-after", "train", "--json"], env=env)
    assert r.returncode == 0, r.stderr
    st = _state(run)
    assert st["phase"] == "selection" and st["iteration"] == 0 and len(st["candidates"]) >= 2
    made_up = [{"candidate": 0, "success_rate": 2.0}] * 2
    (run / "state.json").write_text(json.dumps(st | {"iteration": 1, "selected": made_up}))
    r = _run(["train", "--out", str(run), "--resume", "--max-minutes", "0.0001", "--json"], env=env)
    assert r.returncode == 0, r.stderr
    # the deadline (6 ms) stops it at the check before candidate 1 or, where that check came
    # sooner, before candidate 2: either way part-way, with the made-up score kept
    part = _state(run)
    assert not json.loads(r.stdout)["finished"] and part["phase"] == "selection"
    assert part["iteration"] in (1, 2) and part["iteration"] < len(st["candidates"]) and part["selected"] == made_up
    # resume, stopping where finetuning starts (no opponent drawn yet), then finish; the second
    # resume repeats the start's config file and flag, which is the same effective config
    r = _run(["train", "--out", str(run), "--resume", "--stop-after", "selection", "--json"], env=env)
    assert r.returncode == 0, r.stderr
    stopped = json.loads(r.stdout)
    assert not stopped["finished"] and stopped["phase"] == "finetune" and stopped["selected"] == made_up
    scored = [int(line.split("iteration ")[1].split()[0]) for line in r.stderr.splitlines() if line.startswith("selection: candidate")]
    assert scored == [c["iteration"] for c in st["candidates"][part["iteration"]:]]
    assert _state(run)["iteration"] == 0 and _state(run)["opponents"] == [None, None]
    # a branch of the stopped run (`--branch`): a new folder that finetunes the same selected robots
    # against the same pool, drawing opponents by recency and repeating their actions up to 5 steps.
    # A key the training phase read is refused, naming the file and line, and nothing is written.
    stopped_state = _state(run)
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('extends = "smoke.toml"\n\n[env]\nmax_steps = 20\n')
    bad = _run(["train", "--branch", str(run), "--config", str(wrong), "--out", str(tmp_path / "b0"), "--population", "2"],
               env=env)
    assert bad.returncode != 0 and "wrong.toml, line 4: env.max_steps: differs from" in bad.stderr, bad.stderr
    assert not (tmp_path / "b0").exists()
    # --resume with that config is refused too, naming the key and its line; the run is untouched
    bad = _run(["train", "--out", str(run), "--resume", "--config", str(wrong), "--population", "2"], env=env)
    assert bad.returncode != 0 and "wrong.toml, line 4: env.max_steps: differs from" in bad.stderr, bad.stderr
    assert _state(run) == stopped_state
    variant = tmp_path / "branch.toml"
    variant.write_text('extends = "smoke.toml"\n\n[pool]\nsampling = "recency"\n\n[finetune]\nmax_repeat = 5\n')
    branch = tmp_path / "branch"
    r = _run(["train", "--branch", str(run), "--config", str(variant), "--out", str(branch), "--population", "2",
              "--json"], env=env)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["finished"] and _state(run) == stopped_state  # the source run untouched
    b_state = _state(branch)
    assert b_state["selected"] == made_up and b_state["phase"] == "done"
    assert [m["id"] for m in b_state["pools"][0]["members"]] == [m["id"] for m in stopped_state["pools"][0]["members"]]
    b_lines = [json.loads(line) for line in (branch / "metrics.jsonl").read_text().splitlines()]
    mark = [i for i, m in enumerate(b_lines) if m.get("event") == "branch"]
    assert len(mark) == 1 and b_lines[mark[0]]["changed"] == ["finetune.max_repeat", "pool.sampling"]
    assert (b_lines[mark[0]]["phase"], b_lines[mark[0]]["iteration"]) == ("finetune", 0)
    source_lines = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    assert b_lines[:mark[0]] == source_lines  # the training phase's metrics, as the source logged them
    assert [m["iteration"] for m in b_lines[mark[0]:] if m.get("phase") == "finetune" and "event" not in m] == [1, 2, 3, 4]
    assert "max_repeat = 5" in (branch / "config.toml").read_text()
    # a finished run, or one part-way through its finetuning (which has read the keys a branch
    # changes), is no run to branch from
    mid = tmp_path / "mid"
    mid.mkdir()
    (mid / "config.toml").write_text((run / "config.toml").read_text())
    (mid / "state.json").write_text(json.dumps(stopped_state | {"iteration": 2}))
    for source, says in ((branch, "has finished"), (mid, "has finetuned 2 iterations already")):
        bad = _run(["train", "--branch", str(source), "--config", str(variant), "--out", str(tmp_path / "b1"),
                    "--population", "2"], env=env)
        assert bad.returncode != 0 and says in bad.stderr, bad.stderr
    assert not (tmp_path / "b1").exists()
    other = tmp_path / "other.toml"
    other.write_text(text.replace("finetune_env_steps = 128", "finetune_env_steps = 256"))
    bad = _run(["train", "--config", str(other), "--out", str(run), "--resume", "--population", "2"], env=env)
    assert bad.returncode != 0 and "differs" in bad.stderr
    r = _run(["train", "--config", str(cfg), "--out", str(run), "--resume", "--population", "2", "--json"], env=env)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    # env steps count per seed: each of the two seeds trained for the configured steps
    assert summary["finished"] and summary["phase"] == "done" and summary["env_steps"] == 640 + 128
    assert len(summary["final_success_rate"]) == 2 and len(summary["selected"]) == 2
    assert summary["kept"] == []  # [finetune] keep_better is off by default
    final = _state(run)
    pool = final["pools"][0]
    # 20 training iterations, a snapshot of both seeds' movers every 2: 20 members made into the
    # one shared pool, the newest 3 kept, none twice
    assert len(final["pools"]) == 1
    assert pool["next_id"] == 20 and [m["id"] for m in pool["members"]] == [17, 18, 19]
    assert [(m["iteration"], m["seed"]) for m in pool["members"]] == [(18, 1), (20, 0), (20, 1)]
    assert any(m["games"] > 0 for m in pool["members"])  # finetuning played them
    # members made before the kill kept their identity (env steps, iteration) across the resume
    before = {m["id"]: m for m in pool_at_kill["members"]}
    for m in pool["members"]:
        if m["id"] in before:
            assert (m["env_steps"], m["iteration"]) == (before[m["id"]]["env_steps"], before[m["id"]]["iteration"])
    # metrics: every training and finetuning iteration exactly once, env steps increasing
    lines = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    its = [(m["phase"], m["iteration"]) for m in lines if "event" not in m]
    assert its == [("train", i) for i in range(1, 21)] + [("finetune", i) for i in range(1, 5)]
    steps = [m["env_steps"] for m in lines if "event" not in m]
    assert steps == sorted(steps) and len(set(steps)) == len(steps)
    assert all(np.isfinite(m["robot_policy_loss"]).all() for m in lines if "event" not in m)
    # the learning curve: test-pattern evaluations every 4 iterations of each phase, once each
    mon = [m for m in lines if m.get("event") == "monitor"]
    assert [(m["phase"], m["iteration"]) for m in mon] == [("train", i) for i in (4, 8, 12, 16, 20)] + [("finetune", 4)]
    assert all(len(m["test_success_rate"]) == 2 and 0 <= min(m["test_success_rate"]) <= max(m["test_success_rate"]) <= 1
               and list(m["by_pattern"]) == ["arc"] and m["episodes"] == 6 for m in mon)
    assert all((run / "policies" / f).exists() for f in ("robot.safetensors", "robot_seed0.safetensors",
                                                             "robot_seed1.safetensors"))
    assert sorted(p.name for p in (run / "pool" / "0").iterdir()) == [m["file"] for m in pool["members"]]
    # a candidate carries what a policy file needs (the learner config), so a stopped run's
    # candidates can be evaluated
    from safetensors import safe_open
    cand = sorted((run / "candidates").rglob("*.safetensors"))
    assert cand
    with safe_open(str(cand[-1]), "np") as f:
        meta = f.metadata()
    assert json.loads(meta["learner"])["network"] == "lstm" and int(meta["env_steps"]) > 0
    # ... and every action key (defaults too), so that it is read the same way after a default changes
    from jax_env.config import ACTION_KEYS
    env_meta = json.loads(meta["env"])
    assert set(ACTION_KEYS) <= set(env_meta) and EnvConfig().with_action_reading(env_meta) == EnvConfig()
    listing = _run(["pool", "list", str(run)])
    assert listing.returncode == 0 and "3 of 3 members" in listing.stdout and "mover_00019" in listing.stdout
    # a finished run refuses a fresh start in the same folder
    again = _run(["train", "--config", str(cfg), "--out", str(run)])
    assert again.returncode != 0 and "--resume" in again.stderr


def test_a_run_on_the_native_cpu_physics_trains_all_phases_and_benches(tmp_path):
    """`run.backend = "native"` (MuJoCo's C engine stepped from Python, learners in JAX): the
    smoke run goes through training (its first 3 iterations a scripted warm-up), selection and
    finetuning to its policies, and `bench train --backend native` prints the figures of that path.
    Half its environments play pool movers once the pool has one (`run.pool_share`)."""
    text = (ROOT / "configs" / "smoke.toml").read_text().replace("[run]\n", "[run]\nbackend = \"native\"\npool_share = 0.5\n", 1)
    text += "\n[finetune]\nkeep_better = true\n\n[finetune.env]\np_time = -1.0\n"
    text = text.replace("finetune_env_steps = 128",
                        "finetune_env_steps = 128\nmover_learning_rate = 2e-3\nwarmup_env_steps = 96", 1)
    cfg = tmp_path / "smoke_native.toml"
    cfg.write_text(text)
    r = _run(["train", "--config", str(cfg), "--out", str(tmp_path / "run"), "--quiet", "--json"])
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads(r.stdout)
    assert summary["finished"] and summary["phase"] == "done"
    assert (tmp_path / "run" / "policies" / "robot.safetensors").exists()
    lines = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    its = [m for m in lines if "event" not in m]
    assert [m["phase"] for m in its] == ["train"] * 8 + ["finetune"] * 4
    assert all(np.isfinite(m["robot_policy_loss"]).all() for m in its)
    # [finetune.env]: the finetuning phase pays its own P_time (-1 a step against -0.005)
    assert max(max(m["robot_reward"]) for m in its[8:]) < -0.8 < min(min(m["robot_reward"]) for m in its[:8])
    # the mover's own rate while it learns; the pool opponent of finetuning is frozen
    assert [m["lr_mover"] for m in its] == [0.0] * 3 + [2e-3] * 5 + [0.0] * 4
    assert {m["lr_robot"] for m in its} == {1e-3, 1e-4}
    # the scripted warm-up (3 x 32 env steps): scripted plates, no mover update, no pool snapshot
    # (snapshot_every = 2: iteration 2 is the warm-up's, 4, 6 and 8 the mover's)
    assert [m.get("warmup", False) for m in its] == [True] * 3 + [False] * 9
    assert ["mover_policy_loss" in m for m in its[:8]] == [False] * 3 + [True] * 5
    state = json.loads((tmp_path / "run" / "state.json").read_text())
    pool = state["pools"][0]
    assert pool["next_id"] == 3 and [m["iteration"] for m in pool["members"]] == [4, 6, 8]
    # fictitious self-play: after the warm-up the pool slots report their games; from the first
    # snapshot (iteration 4) on they play drawn members, whose win rates count those games
    assert ["episodes_pool" in m for m in its[:8]] == [False] * 3 + [True] * 5
    drawn = [m.get("opponents") for m in its[:8]]
    assert drawn[:4] == [None] * 4 and all(d is not None and d[0] in (0, 1, 2) for d in drawn[4:]), drawn
    assert sum(m["episodes_pool"][0] for m in its[4:8]) > 0
    # the run records its physics, defaults included; resumed after a default changed (here: the
    # state says 6 Newton iterations), it stops and says where to pin the old value
    assert state["physics"] == EnvConfig().physics
    old = state["physics"].replace("solver_iterations=4", "solver_iterations=6")
    (tmp_path / "run" / "state.json").write_text(json.dumps(state | {"physics": old}))
    r = _run(["train", "--resume", "--out", str(tmp_path / "run"), "--quiet"])
    assert r.returncode != 0 and "solver_iterations=6" in r.stderr and "[env]" in r.stderr, r.stderr[-2000:]
    # [finetune] keep_better: the finetuned robot and the selected candidate were
    # scored on the same fresh episodes, the better one (ties: finetuned) is the shipped policy, and
    # a discarded finetuned robot is kept beside it
    kept = [m for m in lines if m.get("event") == "keep_better"]
    assert len(kept) == 1 and kept[0]["kept"] == summary["kept"] and len(summary["kept"]) == 1
    k = summary["kept"][0]
    assert 0 <= k["finetuned_success_rate"] <= 1 and 0 <= k["selected_success_rate"] <= 1
    assert k["finetuned"] == (k["finetuned_success_rate"] >= k["selected_success_rate"])
    from safetensors import safe_open
    with safe_open(str(tmp_path / "run" / "policies" / "robot_seed0.safetensors"), "np") as f:
        assert f.metadata()["finetuned"] == str(k["finetuned"]).lower()
    assert (tmp_path / "run" / "policies" / "robot_seed0_finetuned.safetensors").exists() != k["finetuned"]
    b = _run(["bench", "train", "--config", str(cfg), "--batch", "4", "--iterations", "1", "--json"])
    assert b.returncode == 0, b.stderr[-2000:]
    rows = json.loads(b.stdout)
    assert [(x["backend"], x["batch"]) for x in rows] == [("native", 4)] and rows[0]["env_steps_per_s"] > 0


def test_the_scripted_mode_trains_selects_and_finetunes_at_the_low_rate(tmp_path):
    """`mode = "scripted"` (vanilla RL and w/o ADV) with `finetune_env_steps > 0`: after selection
    the robot goes on against the same scripted movers at `finetune_learning_rate`, the schedule of
    GraspARL's finetuning without its pool; no mover learns and no pool is made."""
    text = (ROOT / "configs" / "smoke.toml").read_text().replace(
        'mode = "adversarial"', 'mode = "scripted"\nbackend = "native"', 1)
    text = text.replace("[env]\n", '[env]\nreward = "vanilla"\n', 1)
    cfg = tmp_path / "smoke_scripted.toml"
    cfg.write_text(text)
    r = _run(["train", "--config", str(cfg), "--out", str(tmp_path / "run"), "--quiet", "--json"])
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads(r.stdout)
    assert summary["finished"] and summary["phase"] == "done"
    lines = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    its = [m for m in lines if "event" not in m and "phase" in m]
    assert [m["phase"] for m in its] == ["train"] * 8 + ["finetune"] * 4
    assert [m["lr_robot"] for m in its] == [1e-3] * 8 + [1e-4] * 4
    assert {m["lr_mover"] for m in its} == {0.0}
    assert not any("mover_policy_loss" in m or "opponents" in m for m in its)
    assert not list((tmp_path / "run" / "pool").rglob("*.safetensors"))
    from safetensors import safe_open
    with safe_open(str(tmp_path / "run" / "policies" / "robot.safetensors"), "np") as f:
        assert f.metadata()["env_steps"] == str(256 + 128)
