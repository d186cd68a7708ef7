"""How hard does the learned mover push? The plate's motion under pool movers of a training run
against that run's final robot, beside the scripted train and test patterns against the same
robot (native backend, speed ratio drawn in (0, 0.5] per episode as in training). Per source: the
plate's mean speed as a fraction of the episode's bound, the fraction of steps it moves at less
than 10 % of it, its mean yaw rate as a fraction of the bound, the distance of the plate from the
robot's base, and the robot's success rate over the episodes that ended. Speeds are summed over steps before dividing by
the summed bounds, so that the episodes of tiny ratios (bounds near zero) do not dominate. Run from the
repository root:
    .venv/bin/python docs/results/cpu_s19/mover_motion.py [RUN] [SEED] [--members 1,8,16,24,32]
"""

from __future__ import annotations

import json
import sys
import tomllib

import jax
import numpy as np
from safetensors import safe_open

from jax_env import learner, selfplay
from jax_env.config import EnvConfig, TEST_PATTERNS, TRAIN_PATTERNS
from jax_env.env import Env
from jax_env.game import PLATE_BASE
from jax_env.learner import LearnerConfig
from jax_env.trainer import POLICY_PREFIXES, unflatten

args = [a for a in sys.argv[1:]]
members = [1, 8, 16, 24, 32]
if "--members" in args:
    i = args.index("--members")
    members = [int(m) for m in args[i + 1].split(",")]
    del args[i:i + 2]
RUN = args[0] if args else "runs/s17_open_pads_6m"
SEED = int(args[1]) if len(args) > 1 else 0
B, STEPS = 64, 300


def load(path: str, cfg: LearnerConfig, obs_dim: int, act_dim: int):
    with safe_open(path, "np") as f:
        flat = {k: f.get_tensor(k) for k in f.keys()}
        meta = f.metadata() or {}
    template = learner.init(jax.random.key(0), cfg, obs_dim, act_dim)
    return unflatten(template, flat, POLICY_PREFIXES), meta


robot_file = f"{RUN}/policies/robot_seed{SEED}.safetensors"
with safe_open(robot_file, "np") as f:
    rmeta = f.metadata()
env_cfg = EnvConfig.from_dict(json.loads(rmeta["env"]))
state = json.load(open(f"{RUN}/state.json"))
# one pool per seed, or one shared by the seeds (run.population)
POOL = SEED if len(state["pools"]) > 1 else 0
pool = {m["id"]: m for m in state["pools"][POOL]["members"]}
run_cfg = tomllib.load(open(f"{RUN}/config.toml", "rb"))
robot_cfg = LearnerConfig.from_dict(run_cfg["robot"])
mover_cfg = LearnerConfig.from_dict(run_cfg["mover"])


def measure(env: Env, robot, mover) -> dict:
    lay = env.layout
    s = env.reset(jax.random.key(100 + SEED), batch=B)
    c = selfplay.init_carry(s, robot, mover)
    roll = selfplay.NativeRollout(env, train_mover=False)
    phys = c.env.phys
    c = c.replace(env=c.env.replace(phys=None))
    speed, bounds, still, yaw, yaw_bounds, dist, succ, ended = [], [], [], [], [], [], 0, 0
    for k in jax.random.split(jax.random.key(7), STEPS):
        g = c.env.game
        acted, gm, ctrl = roll._act(robot, mover, None, c, k)
        phys, qpos, qvel, c_any, c_last = env.backend.step(phys, np.asarray(ctrl), np.asarray(gm.obj_id))
        c, out = roll._post(c, acted, gm, qpos, qvel, c_any, c_last)
        v = np.asarray(qvel)[:, lay.plate_v]
        bound = np.asarray(g.ratio) * env_cfg.robot_speed
        live = ~np.asarray(out["done"])
        frac = np.linalg.norm(v[:, :2], axis=1) / np.maximum(bound, 1e-9)
        speed.append(np.linalg.norm(v[:, :2], axis=1)[live]); bounds.append(bound[live])
        still.append((frac < 0.1)[live])
        yaw.append(np.abs(v[:, 2])[live]); yaw_bounds.append((np.asarray(g.ratio) * env_cfg.mover_yaw_rate)[live])
        xy = np.asarray(qpos)[:, lay.plate_q][:, :2] + np.asarray(PLATE_BASE)
        dist.append(np.linalg.norm(xy, axis=1)[live])
        succ += int(np.asarray(out["success"]).sum()); ended += int(np.asarray(out["done"]).sum())
        g = c.env.game
        phys = env.backend.reset_where(np.asarray(g.terminated | g.truncated), phys, np.asarray(g.qpos, np.float64))
    cat = np.concatenate
    return {"speed": float(cat(speed).sum() / cat(bounds).sum()), "mps": float(cat(speed).mean()),
            "still": float(cat(still).mean()), "yaw": float(cat(yaw).sum() / cat(yaw_bounds).sum()),
            "dist": float(cat(dist).mean()), "sr": succ / max(ended, 1), "episodes": ended}


rows = []
learned = Env(env_cfg, backend="native", patterns=TRAIN_PATTERNS)
probe = learned.reset(jax.random.key(0), batch=1).game
obs_m = probe.obs_mover.shape[-1]
robot, _ = load(robot_file, robot_cfg, probe.obs_robot.shape[-1], 5)  # loaded once, played against every mover
for mid in members:
    m = pool[mid]
    mover, _ = load(f"{RUN}/pool/{POOL}/{m['file']}", mover_cfg, obs_m, 3)
    rows.append((f"pool member {mid} ({m['env_steps'] / 1e6:.2f} M steps, win rate {m['win_rate']:.2f})",
                 measure(learned, robot, mover)))
    print(rows[-1], flush=True)
for name, pats in (("scripted train patterns (line, sine, circle)", TRAIN_PATTERNS),
                   ("scripted test patterns (arc, oval, random waypoint, random action)", TEST_PATTERNS)):
    rows.append((name, measure(Env(env_cfg, backend="native", patterns=pats), robot, None)))
    print(rows[-1], flush=True)

print(f"\n{RUN}, seed {SEED}: its final robot against each mover; {B} environments x {STEPS} steps\n")
print("| mover | plate speed (m/s) | speed / bound | steps below 10 % | yaw rate / bound | plate from base (m) | robot SR | episodes |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for name, r in rows:
    print(f"| {name} | {r['mps']:.3f} | {r['speed']:.2f} | {r['still']:.2f} | {r['yaw']:.2f} | {r['dist']:.3f} | {r['sr']:.2f} | {r['episodes']} |")
