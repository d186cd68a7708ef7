"""The training backend the Rust orchestrator drives (`orchestrator/src/train.rs`): batched
self-play of `seeds` independent robot/mover pairs on the device, one call per iteration.

Rust owns the loop, the phases, the schedules (γ1, learning rates), the model pool, the
checkpoints and the metrics; this object owns the device state and does the numerical work.
Everything crossing the boundary is plain: numbers, lists, JSON strings, and parameter maps as
lists of `(name, dtype, shape, bytes)` (one map per seed).

    t = Trainer(json.dumps({"batch": 4096, "unroll": 32, "seeds": 3, ...}))
    t.start("adversarial")                      # or "scripted", "finetune"; resets the envs
    m = t.iterate(it, gamma_robot, gamma_mover, lr_robot, lr_mover)   # JSON metrics per seed
    maps = t.get_state("robot")                 # full learner state per seed (params, Adam, norm)
    t.set_state("robot", maps); t.set_opponents(mover_policy_maps)
    r = t.evaluate(robot_policy_maps, objects, patterns, ratio_lo, ratio_hi, seed)

Seeds are vmapped: every array of the learner and environment state has a leading seed axis.
Iteration keys are `fold_in(seed, phase, iteration)`, so a resumed run draws the same keys.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from typing import Any, Sequence

import jax
import jax.numpy as jnp
import numpy as np

from . import devices, learner, selfplay
from .commands import device_name
from .config import ACTION_KEYS, EnvConfig, PATTERNS, TRAIN_PATTERNS
from .env import Env
from .learner import LearnerConfig, LearnerState

TRAINER_KEYS = {"env", "robot", "mover", "batch", "unroll", "seeds", "seed", "train_patterns", "augment", "devices",
                "distributed", "backend", "scripted_share", "pool_share", "finetune_env"}
PHASES = ("adversarial", "scripted", "finetune")
POLICY_PREFIXES = ("params/", "norm/")
Map = list[tuple[str, str, list[int], bytes]]


def _key_name(k: Any) -> str:
    for attr in ("name", "key", "idx"):
        if hasattr(k, attr):
            return str(getattr(k, attr))
    return str(k)


def flatten(st: LearnerState) -> dict[str, jax.Array]:
    """A learner state as a flat name -> array map: `params/...`, `opt/...`, `norm/...`, `step`."""
    tree = {"params": st.params, "opt": st.opt_state, "norm": st.norm, "step": st.step}
    leaves = jax.tree_util.tree_flatten_with_path(tree)[0]
    return {"/".join(_key_name(k) for k in path): leaf for path, leaf in leaves}


def unflatten(template: LearnerState, flat: dict[str, Any], prefixes: Sequence[str] | None = None) -> LearnerState:
    """Loads `flat` into `template` (names, shapes and dtypes must match). With `prefixes`, only
    the names that start with one of them are loaded (e.g. a policy: params and norm)."""
    tree = {"params": template.params, "opt": template.opt_state, "norm": template.norm, "step": template.step}
    leaves, treedef = jax.tree_util.tree_flatten_with_path(tree)
    names = ["/".join(_key_name(k) for k in path) for path, _ in leaves]
    wanted = [n for n in names if prefixes is None or n.startswith(tuple(prefixes))]
    missing = [n for n in wanted if n not in flat]
    if missing:
        raise ValueError(f"parameter map lacks {len(missing)} entries, e.g. {missing[0]!r}")
    extra = sorted(set(flat) - set(names))
    if extra:
        raise ValueError(f"parameter map has unexpected entries, e.g. {extra[0]!r}")
    new = []
    for name, (_, leaf) in zip(names, leaves):
        if name not in wanted:
            new.append(leaf)
            continue
        arr, leaf = np.asarray(flat[name]), jnp.asarray(leaf)
        if arr.shape != leaf.shape:
            raise ValueError(f"parameter {name!r} has shape {arr.shape}, expected {tuple(leaf.shape)}")
        new.append(jnp.asarray(arr, leaf.dtype))
    t = jax.tree_util.tree_unflatten(treedef, new)
    return template.replace(params=t["params"], opt_state=t["opt"], norm=t["norm"], step=t["step"])


def to_map(flat: dict[str, Any], prefixes: Sequence[str] | None = None) -> Map:
    out = []
    for name, a in flat.items():
        if prefixes is not None and not name.startswith(tuple(prefixes)):
            continue
        a = np.asarray(a)
        dt = {"float32": "F32", "int32": "I32"}.get(a.dtype.name)
        if dt is None:
            a, dt = a.astype(np.float32), "F32"
        out.append((name, dt, list(a.shape), np.ascontiguousarray(a).astype(a.dtype.newbyteorder("<")).tobytes()))
    return out


def from_map(m: Map) -> dict[str, np.ndarray]:
    out = {}
    for name, dt, shape, data in m:
        dtype = {"F32": "<f4", "I32": "<i4"}.get(dt)
        if dtype is None:
            raise ValueError(f"parameter {name!r}: unsupported dtype {dt}")
        a = np.frombuffer(data, dtype)
        if a.size != int(np.prod(shape)):
            raise ValueError(f"parameter {name!r}: {a.size} values for shape {shape}")
        out[name] = a.reshape(shape)
    return out


def policy_template(learner_json: str, obs_dim: int, act_dim: int) -> LearnerState:
    """A learner built from a policy file's `learner` metadata, to load its parameters into.
    Reuse one per config: its static parts (network, optimiser) key the jit cache."""
    return learner.init(jax.random.key(0), LearnerConfig.from_dict(json.loads(learner_json or "{}")), obs_dim, act_dim)


def policy_from_map(template: LearnerState, m: Map) -> LearnerState:
    """A policy file's parameters (a `policy` map: params and observation statistics)."""
    return unflatten(template, from_map(m), POLICY_PREFIXES)


def _stack(trees: list[Any]) -> Any:
    return jax.tree.map(lambda *xs: jnp.stack(xs), *trees)


def _index(tree: Any, i: int) -> Any:
    return jax.tree.map(lambda x: x[i], tree)


def _all_finite(tree: Any) -> jax.Array:
    leaves = [jnp.all(jnp.isfinite(x)) for x in jax.tree.leaves(tree) if jnp.issubdtype(x.dtype, jnp.floating)]
    return jnp.all(jnp.stack(leaves)) if leaves else jnp.asarray(True)


def _compilation_cache() -> None:
    """Keeps compiled programs on disk: a resumed run, or the next run of the same shapes, skips
    the minutes of XLA compilation of the MJX step. On by default on accelerators; on CPUs only
    where `GRASPARL_JAX_CACHE` names a folder (XLA:CPU's cache is tied to the host's features)."""
    if jax.config.jax_compilation_cache_dir:
        return
    path = os.environ.get("GRASPARL_JAX_CACHE")
    if not path and jax.default_backend() == "cpu":
        return
    path = path or os.path.join(os.path.expanduser("~"), ".cache", "grasparl", "jax")
    jax.config.update("jax_compilation_cache_dir", path)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)


class Trainer:
    def __init__(self, config_json: str = "{}"):
        cfg: dict[str, Any] = json.loads(config_json or "{}")
        unknown = sorted(set(cfg) - TRAINER_KEYS)
        if unknown:
            raise ValueError(f"unknown trainer setting(s): {', '.join(unknown)}")
        if int((cfg.get("distributed") or {}).get("processes", 1)) > 1 and cfg.get("backend", "mjx") != "mjx":
            raise ValueError("a run of several processes needs the mjx backend")
        devices.init_distributed(cfg.get("distributed"))  # before anything starts the XLA backend
        _compilation_cache()
        self.env_cfg = EnvConfig.from_dict(cfg.get("env"))
        self.robot_cfg = LearnerConfig.from_dict(cfg.get("robot"))
        self.mover_cfg = LearnerConfig.from_dict(cfg.get("mover"))
        self.batch = int(cfg.get("batch", 64))
        self.unroll = int(cfg.get("unroll", 32))
        self.seeds = int(cfg.get("seeds", 1))
        self.seed = int(cfg.get("seed", 0))
        self.augment = tuple(int(x) for x in cfg.get("augment", (3, 3, 3)))
        patterns = tuple(cfg.get("train_patterns", TRAIN_PATTERNS))
        if self.batch < 1 or self.unroll < 1 or self.seeds < 1:
            raise ValueError("batch, unroll and seeds must be positive")
        if len(self.augment) != 3 or self.augment[0] < 0 or min(self.augment[1:]) < 1:
            raise ValueError("augment is [max_delay >= 0, max_hold >= 1, max_repeat >= 1]")
        # the mixed opponent: in phases with a mover, this share of each seed's environments (the
        # first ones) keeps the scripted train patterns; the mover learns from the others only
        share = float(cfg.get("scripted_share", 0.0))
        self.scripted_slots = int(round(share * self.batch))
        if not 0.0 <= share < 1.0 or self.scripted_slots >= self.batch:
            raise ValueError("scripted_share must be in [0, 1) and leave the mover at least one environment")
        # fictitious self-play: in the adversarial phase the next this share of the environments
        # plays a frozen pool member (set_opponents), the learning mover the rest
        pool_share = float(cfg.get("pool_share", 0.0))
        self.pool_slots = int(round(pool_share * self.batch))
        if not 0.0 <= pool_share < 1.0 or self.scripted_slots + self.pool_slots >= self.batch:
            raise ValueError("pool_share must be in [0, 1) and, with scripted_share, leave the mover at least one "
                             "environment")
        # "mjx": everything inside jit on any device; "native": MuJoCo's C physics on the CPU cores
        # (selfplay.NativeRollout), the learners still in JAX
        self.backend = str(cfg.get("backend", "mjx"))
        if self.backend not in ("mjx", "native"):
            raise ValueError(f"backend must be 'mjx' or 'native', got {self.backend!r}")
        # environments split across the local devices (devices.py); 0 = all of them
        self.mesh = devices.make_mesh(int(cfg.get("devices", 0)), self.batch) if self.backend == "mjx" else None
        self.env = Env(self.env_cfg, backend=self.backend, patterns=patterns)
        # `[finetune.env]`: the finetuning phase's rewards, if they differ (same physics)
        ft_cfg = self.env_cfg.with_rewards(cfg.get("finetune_env"))
        self.env_finetune = self.env if ft_cfg is self.env_cfg else Env(ft_cfg, backend=self.backend,
                                                                         patterns=patterns)
        probe = self.env.reset(jax.random.key(0), batch=1).game
        self.obs_robot, self.obs_mover = probe.obs_robot.shape[-1], probe.obs_mover.shape[-1]
        base = jax.random.key(self.seed)
        keys = jnp.stack([jax.random.fold_in(base, s) for s in range(self.seeds)])
        self.keys = keys
        self.robot = jax.vmap(lambda k: learner.init(jax.random.fold_in(k, 1), self.robot_cfg, self.obs_robot, 5))(keys)
        self.mover = jax.vmap(lambda k: learner.init(jax.random.fold_in(k, 2), self.mover_cfg, self.obs_mover, 3))(keys)
        self.opponent = self.mover   # the frozen mover of finetuning (set_opponents)
        self.phase: str | None = None
        self.carry: selfplay.Carry | None = None
        self._iterate = jax.jit(self._iterate_all, static_argnames=("phase",))
        self._evaluate = jax.jit(self._evaluate_all, static_argnames=("steps",))
        self._learn_all_j = jax.jit(self._learn_all, static_argnames=("train_mover",))
        self._native: dict[tuple[bool, bool], selfplay.NativeRollout] = {}

    # ------------------------------------------------------------------ what Rust asks once
    def info(self) -> str:
        count = lambda st: int(sum(np.prod(x.shape[1:]) for x in jax.tree.leaves(st.params)))
        return json.dumps({"device": device_name(), "devices": devices.count(self.mesh), "backend": self.backend,
                           "processes": jax.process_count(), "process_index": jax.process_index(),
                           "seeds": self.seeds, "batch": self.batch,
                           "unroll": self.unroll, "env_steps_per_iteration": self.seeds * self.batch * self.unroll,
                           "obs_robot": self.obs_robot, "obs_mover": self.obs_mover,
                           "robot_parameters": count(self.robot), "mover_parameters": count(self.mover),
                           "max_steps": self.env_cfg.max_steps, "patterns": list(PATTERNS),
                           # written into every policy file, so that its actions stay read this way
                           # whatever later defaults become (EnvConfig.with_action_reading)
                           "action_reading": {k: getattr(self.env_cfg, k) for k in ACTION_KEYS},
                           "physics": self.env_cfg.physics})

    # ------------------------------------------------------------------ phases and iterations
    def start(self, phase: str, reset_seed: int = 0) -> None:
        """Enters a phase: fresh environments (and network carries) for every seed."""
        if phase not in PHASES:
            raise ValueError(f"unknown phase {phase!r}; choose from {', '.join(PHASES)}")
        S, B = self.seeds, self.batch
        s = self.env.reset(jax.random.fold_in(jax.random.key(self.seed), 1000 + reset_seed), batch=S * B)
        mover = self._mover_of(phase)
        aug = self.augment if phase == "finetune" else None
        opp = self._plays_opponent(phase)
        self.phase = phase
        if self.backend == "native":
            # one carry per seed (its physics state numpy, outside jit); seeds run one after another
            part = lambda i: jax.tree.map(lambda x: x[i * B:(i + 1) * B], s)
            self.carry = [selfplay.init_carry(part(i), _index(self.robot, i),
                                              None if mover is None else _index(mover, i), aug, opp)
                          for i in range(S)]
            return
        s = jax.tree.map(lambda x: x.reshape((S, B) + x.shape[1:]), s)
        self.carry = jax.vmap(lambda e, r, m: selfplay.init_carry(e, r, m, aug, opp))(
            s, self.robot, mover) if mover is not None else jax.vmap(lambda e, r: selfplay.init_carry(e, r, None))(
            s, self.robot)
        self.carry = devices.shard(self.carry, self.mesh, B, axis=1)

    def _env_of(self, phase: str) -> Env:
        """The environment whose rewards a phase pays (`[finetune.env]` for finetuning)."""
        return self.env_finetune if phase == "finetune" else self.env

    def _mover_of(self, phase: str) -> LearnerState | None:
        """The learning mover, none (scripted movers) or the frozen pool opponent."""
        return {"adversarial": self.mover, "scripted": None, "finetune": self.opponent}[phase]

    def _plays_opponent(self, phase: str) -> bool:
        """Whether `phase` has pool slots: the adversarial phase with `pool_share`. Until the
        orchestrator sets one (the pool is empty), they play the mover's initial policy."""
        return phase == "adversarial" and self.pool_slots > 0

    def _opponent_of(self, phase: str) -> LearnerState | None:
        """The frozen opponent of `phase`'s pool slots, or none without them."""
        return self.opponent if self._plays_opponent(phase) else None

    def _iterate_one(self, robot: LearnerState, mover: LearnerState | None, opponent: LearnerState | None,
                     carry: selfplay.Carry, key: jax.Array, gamma_r, gamma_m, lr_r, lr_m, phase: str):
        k_roll, k_r, k_m = jax.random.split(key, 3)
        train_mover = phase == "adversarial"
        robot = learner.set_learning_rate(robot, lr_r)
        carry, seg_r, seg_m, stats = selfplay.rollout(self._env_of(phase), robot, mover, carry, k_roll, self.unroll,
                                                      train_mover=train_mover, scripted_slots=self.scripted_slots,
                                                      opponent=opponent, pool_slots=self.pool_slots)
        robot, mover, metrics = self._learn(robot, mover, seg_r, seg_m, stats, k_r, k_m, gamma_r, gamma_m, lr_m,
                                            train_mover)
        return robot, mover, carry, metrics

    def _learn(self, robot, mover, seg_r, seg_m, stats, k_r, k_m, gamma_r, gamma_m, lr_m, train_mover: bool):
        """Both agents' updates on their segments (one seed), with the finiteness checks."""
        # where a non-finite update came from: the rollout (physics, observations) or the learner
        rollout_ok = _all_finite((seg_r.obs, seg_r.reward, seg_r.value, seg_r.logp, seg_r.raw))
        robot, m_r = learner.update(robot, seg_r, k_r, gamma_r)
        metrics = {**stats, **{f"robot_{k}": v for k, v in m_r.items()},
                   "rollout_nonfinite": (~rollout_ok).astype(jnp.float32)}
        finite = _all_finite(robot.params) & _all_finite(m_r)
        if train_mover:
            mover = learner.set_learning_rate(mover, lr_m)
            mover, m_m = learner.update(mover, seg_m, k_m, gamma_m)
            metrics.update({f"mover_{k}": v for k, v in m_m.items()})
            finite = finite & _all_finite(mover.params) & _all_finite(m_m)
        metrics["finite"] = finite
        return robot, mover, metrics

    def _iterate_native(self, keys, gamma_r, gamma_m, lr_r, lr_m):
        """One iteration on the native backend: per seed, the Python-stepped rollout; then one
        jitted update of every seed at once, with the keys and the update of `_iterate_one`."""
        train_mover = self.phase == "adversarial"
        env = self._env_of(self.phase)
        key = (train_mover, env is self.env)  # scripted and finetune phases share one unless rewards differ
        if key not in self._native:
            self._native[key] = selfplay.NativeRollout(env, train_mover, self.scripted_slots,
                                                       self.pool_slots if train_mover else 0)
        roll = self._native[key]
        movers = self._mover_of(self.phase)
        opponents = self._opponent_of(self.phase)
        ks = jax.vmap(lambda k: jax.random.split(k, 3))(keys)
        k_roll, k_r, k_m = ks[:, 0], ks[:, 1], ks[:, 2]
        segs = []
        for i in range(self.seeds):
            # acting only: `_learn_all` sets the learning rate of the update
            robot = _index(self.robot, i)
            mover = None if movers is None else _index(movers, i)
            opponent = None if opponents is None else _index(opponents, i)
            self.carry[i], seg_r, seg_m, stats = roll(robot, mover, self.carry[i], k_roll[i], self.unroll, opponent)
            segs.append((seg_r, seg_m, stats))
        # the seeds' updates vmapped, as on MJX: one call with batched matrices instead of S
        # small ones (3 seeds x 256 on 2 CPU cores: 850 against 808 env steps/s, both at once)
        seg_r, seg_m, stats = _stack(segs)
        robot, mover, metrics = self._learn_all_j(self.robot, movers, seg_r, seg_m, stats, k_r, k_m, gamma_r,
                                                  gamma_m, lr_r, lr_m, train_mover=train_mover)
        return robot, mover if train_mover else movers, self.carry, metrics

    def _learn_all(self, robot, mover, seg_r, seg_m, stats, k_r, k_m, gamma_r, gamma_m, lr_r, lr_m,
                   train_mover: bool):
        """`_learn` of every seed (stacked states, segments and keys)."""
        f = lambda r, m, sr, sm, st, kr, km: self._learn(learner.set_learning_rate(r, lr_r), m, sr, sm, st, kr, km,
                                                         gamma_r, gamma_m, lr_m, train_mover)
        return jax.vmap(f)(robot, mover, seg_r, seg_m, stats, k_r, k_m)

    def _iterate_all(self, robot, mover, opponent, carry, keys, gamma_r, gamma_m, lr_r, lr_m, phase: str):
        f = lambda r, m, o, c, k: self._iterate_one(r, m, o, c, k, gamma_r, gamma_m, lr_r, lr_m, phase)
        if mover is None:
            r, _, c, m = jax.vmap(lambda r, c, k: f(r, None, None, c, k))(robot, carry, keys)
            return r, None, devices.constrain(c, self.mesh, self.batch, axis=1), m
        if opponent is None:
            r, mv, c, m = jax.vmap(lambda r, m, c, k: f(r, m, None, c, k))(robot, mover, carry, keys)
        else:
            r, mv, c, m = jax.vmap(f)(robot, mover, opponent, carry, keys)
        return r, mv, devices.constrain(c, self.mesh, self.batch, axis=1), m

    def iterate(self, iteration: int, gamma_robot: float, gamma_mover: float, lr_robot: float,
                lr_mover: float, attempt: int = 0) -> str:
        """One rollout of `unroll` steps and one update per agent, for every seed. `attempt`
        counts rollbacks, so a rolled-back iteration draws fresh keys."""
        if self.phase is None or self.carry is None:
            raise RuntimeError("iterate before start")
        phase_id = PHASES.index(self.phase)
        fold = lambda k: jax.random.fold_in(jax.random.fold_in(jax.random.fold_in(k, phase_id), iteration), attempt)
        keys = jax.vmap(fold)(self.keys)
        mover = self._mover_of(self.phase)
        t0 = time.perf_counter()
        args = (jnp.float32(gamma_robot), jnp.float32(gamma_mover), jnp.float32(lr_robot), jnp.float32(lr_mover))
        if self.backend == "native":
            robot, mover, carry, metrics = self._iterate_native(keys, *args)
        else:
            opponent = self._opponent_of(self.phase)
            robot, mover, carry, metrics = devices.call(self._iterate, self.robot, mover, opponent, self.carry, keys,
                                                        *args, phase=self.phase)
        metrics = devices.fetch(metrics)
        seconds = time.perf_counter() - t0
        self.robot, self.carry = robot, carry
        if self.phase == "adversarial":
            self.mover = mover
        # JSON has no NaN: non-finite values travel as null
        clean = lambda v: [x if np.isfinite(x) else None for x in np.asarray(v, float).reshape(-1).tolist()]
        out = {k: clean(v) for k, v in metrics.items() if k != "finite"}
        out["finite"] = np.asarray(metrics["finite"]).astype(bool).tolist()
        out["seconds"] = seconds
        return json.dumps(out)

    # ------------------------------------------------------------------ parameters in and out
    def _agent(self, agent: str) -> LearnerState:
        if agent not in ("robot", "mover"):
            raise ValueError(f"agent must be 'robot' or 'mover', got {agent!r}")
        return self.robot if agent == "robot" else self.mover

    def get_state(self, agent: str, part: str = "full") -> list[Map]:
        """One map per seed: the full learner state (`full`) or the policy (`policy`: parameters
        and observation statistics)."""
        if part not in ("full", "policy"):
            raise ValueError(f"part must be 'full' or 'policy', got {part!r}")
        flat = devices.fetch(flatten(self._agent(agent)))
        prefixes = POLICY_PREFIXES if part == "policy" else None
        return [to_map({k: v[s] for k, v in flat.items()}, prefixes) for s in range(self.seeds)]

    def _load(self, template: LearnerState, maps: Sequence[Map], part: str) -> LearnerState:
        if len(maps) != self.seeds:
            raise ValueError(f"{len(maps)} parameter maps for {self.seeds} seeds")
        prefixes = POLICY_PREFIXES if part == "policy" else None
        return _stack([unflatten(_index(template, s), from_map(m), prefixes) for s, m in enumerate(maps)])

    def set_state(self, agent: str, maps: Sequence[Map], part: str = "full") -> None:
        st = self._load(self._agent(agent), maps, part)
        if agent == "robot":
            self.robot = st
        else:
            self.mover = st

    def set_opponents(self, maps: Sequence[Map]) -> None:
        """The frozen mover policy each seed plays in finetuning, or in the adversarial phase's
        pool slots (pool members)."""
        self.opponent = self._load(self.mover, maps, "policy")
        phase = self.phase or ""
        field = "mover" if phase == "finetune" else "opponent" if self._plays_opponent(phase) else None
        if field is not None and self.carry is not None:
            B = self.batch
            fresh = learner.init_carry(self.mover_cfg, self.obs_mover, B)
            # a new opponent starts from a fresh recurrent state
            if self.backend == "native":
                self.carry = [c.replace(**{field: fresh}) for c in self.carry]
                return
            self.carry = self.carry.replace(**{field: jax.tree.map(
                lambda x: jnp.broadcast_to(x, (self.seeds,) + x.shape), fresh)})

    def agree(self, flag: bool) -> bool:
        """Process 0's value of a clock-made decision (checkpoint due, time up) on every process."""
        return devices.agree(flag)

    def inject_nan(self) -> None:
        """Fault injection for the rollback test: poisons the robot's parameters."""
        self.robot = self.robot.replace(params=jax.tree.map(lambda x: x * jnp.nan, self.robot.params))

    # ------------------------------------------------------------------ evaluation
    def _evaluate_all(self, robot, cells, key, steps: int):
        s = self.env.reset(key, cells=cells)
        return selfplay.evaluate(self.env, robot, s, jax.random.fold_in(key, 7), steps, seeds=self.seeds)

    def evaluate(self, maps: Sequence[Map] | None, objects_: Sequence[int], patterns: Sequence[int],
                 ratio_lo: Sequence[float], ratio_hi: Sequence[float], seed: int) -> str:
        """First episodes of the given slots (object, pattern, speed interval) with each seed's
        deterministic robot policy (`maps`, or the current robots when None), against scripted
        movers. Per seed and slot: success, length, collided, fell."""
        n = len(objects_)
        if not (len(patterns) == len(ratio_lo) == len(ratio_hi) == n) or n == 0:
            raise ValueError("evaluate needs one object, pattern and speed interval per slot")
        robot = self.robot if maps is None else self._load(self.robot, maps, "policy")
        cells = self.env.cells(n, obj=jnp.asarray(objects_, jnp.int32), pattern=jnp.asarray(patterns, jnp.int32),
                               ratio=(jnp.asarray(ratio_lo, jnp.float32), jnp.asarray(ratio_hi, jnp.float32)))
        if self.backend == "native":
            key, steps = jax.random.key(seed), self.env_cfg.max_steps
            s = self.env.reset(key, cells=cells)  # every seed plays the same episodes (states are not mutated)
            per_seed = [selfplay.evaluate(self.env, _index(robot, i), s, jax.random.fold_in(key, 7), steps)
                        for i in range(self.seeds)]
            r = jax.device_get(_stack(per_seed))
        else:
            # the sweep's slots split across the devices like the training batch (when they divide)
            mesh = self.mesh if n % devices.count(self.mesh) == 0 else None
            cells = devices.shard(cells, mesh, n, axis=0)
            r = devices.call(self._evaluate, robot, cells, jax.random.key(seed), steps=self.env_cfg.max_steps)
            r = devices.fetch(r)
        return json.dumps({k: np.asarray(v).astype(int if k == "length" else bool).tolist() for k, v in r.items()})



def check_config(tables_json: str) -> str:
    """Validates the `env`, `robot`, `mover` and `finetune.env` tables of a training config;
    returns a JSON list of problems `{table, key, message}` (key None when the table as a whole is
    wrong)."""
    tables: dict[str, Any] = json.loads(tables_json)
    checks = {"env": EnvConfig, "robot": LearnerConfig, "mover": LearnerConfig}
    out = []
    for table, cls in checks.items():
        d = tables.get(table) or {}
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        for k in unknown:
            out.append({"table": table, "key": k, "message": f"unknown key; expected one of {', '.join(sorted(known))}"})
        if unknown:
            continue
        try:
            cls.from_dict(d)
        except (TypeError, ValueError) as e:
            out.append(_problem(table, d, e))
    ft = tables.get("finetune.env") or {}
    if ft and not out:
        try:
            EnvConfig.from_dict(tables.get("env")).with_rewards(ft)
        except (TypeError, ValueError) as e:
            out.append(_problem("finetune.env", ft, e))
    return json.dumps(out)


def _problem(table: str, d: dict[str, Any], e: Exception) -> dict[str, Any]:
    """A config error as `check_config` reports it, with the key of `d` its message names."""
    msg = str(e)
    key = next((k for k in d if f".{k}" in msg or f"{k} " in msg), None)
    return {"table": table, "key": key, "message": msg}
