"""Environment configuration: every constant of the game (SPEC §1), with the spec's defaults.

The Rust orchestrator validates the TOML file (unknown keys, ranges, file and line) and passes
the `[env]` table here as a dict; `EnvConfig.from_dict` is strict as well, so Python callers get
the same errors.
"""

from __future__ import annotations

import dataclasses
from typing import Any

# The [env] keys that say how a learned robot's action is read. A policy file carries its own
# (its `env` metadata) and is evaluated and recorded with them, whatever the environment's.
ACTION_KEYS = ("robot_action", "target_xy", "target_z", "target_yaw", "target_yaw_offset")

PATTERNS = ("line", "sine", "circle", "arc", "oval", "random_waypoint", "random_action", "trajectory")
TRAIN_PATTERNS = ("line", "sine", "circle")
TEST_PATTERNS = ("arc", "oval", "random_waypoint", "random_action")

# The [env] keys of the robot's reward (SPEC §1's terms and the choices between their forms): the
# ones `[finetune.env]` may set differently for the finetuning phase. The physics, the
# observations and the action reading stay the training phase's, so the selected robot acts in
# the same game and only what it is paid for changes.
REWARD_KEYS = ("reward", "r_success", "p_out", "w_dis", "r_box", "r_box_mode", "r_box_region", "p_coll",
               "collision_check", "collision_rule", "pad_slide_max", "p_time", "d_safe")


@dataclasses.dataclass(frozen=True)
class EnvConfig:
    # timing
    control_dt: float = 0.05          # s per control step
    substeps: int = 10                # physics steps per control step (timestep 0.005 s)
    # constraint solver (Newton) of every backend. MJX runs every iteration (native MuJoCo stops
    # once converged) and needs at least 4 Newton iterations: with 3 (and 5 or 8 line searches) the
    # shipped vanilla policy's cube fell off the moving plate in 44-45 of 192 episodes on MJX
    # against 10-15 with 4 to 6 (4 / 4, 4 / 6, 4 / 8 alike); 4 / 4 since session 40 (4 / 6 in
    # session 39, 6 / 8 before): 1.07x the control steps/s of 4 / 6 on an H100 with 16 contacts
    # (docs/results/cpu_s38, cpu_s40, gpu_s38, gpu_s40, README "Solver")
    solver_iterations: int = 4
    ls_iterations: int = 4
    # MJX only: at most this many contacts per friction dimension (condim 1, condim 3) enter the
    # solver, the nearest first (MJX's `max_contact_points`); 0 keeps every candidate slot (79,
    # 222 constraint rows). MJX solves a fixed-size problem, so the slots that are far apart cost
    # as much as touching ones; native MuJoCo keeps only real contacts whatever this says.
    # 6 (12 contacts, 41 rows) since session 40, 16 (91 rows) in sessions 37-39: at 4 / 4,
    # 155,855 control steps/s at batch 8192 on an H100 against 125,769 with 16, and the
    # fidelity figures within noise of 16 or closer to native MuJoCo's (docs/results/cpu_s40).
    max_contacts: int = 6
    max_steps: int = 300              # episode limit
    # robot
    robot_speed: float = 0.15         # m/s, end-effector translation limit
    robot_yaw_rate: float = 0.75      # rad/s
    robot_area_low: tuple[float, float, float] = (0.20, -0.50, 0.055)
    robot_area_high: tuple[float, float, float] = (0.60, 0.50, 0.30)
    home_tcp: tuple[float, float, float] = (0.40, 0.0, 0.25)
    jaw_yaw_limit: float = 2.6       # rad: the commanded jaw yaw stays within +-this
    ik_iterations: int = 4
    ik_damping: float = 0.02
    cmd_leash: float = 0.02           # m: commanded pose kept this close to the real TCP
    # The grasp primitive: once the closed gripper holds the object between both pads, it stays
    # closed and lifts at robot_speed (the paper's "closes and lifts"; the policy chooses where and
    # when to close, not the lift). false: the policy must keep g closed and lift with z itself.
    auto_lift: bool = True
    grasp_settle_steps: int = 4       # control steps of closing before the lift (0.2 s)
    # How a learned robot's action is read (selfplay, evaluation, recordings; the baselines and
    # the oracle command velocities directly). "target": [x, y, z, θ] is the gripper's goal
    # relative to the object, as the paper's "3D position and yaw relative to the object" (x, y in
    # the object's yaw frame within ±target_xy, z from target_z[0] to target_z[1] about the object's
    # top, θ·target_yaw about its yaw), reached at the speed limits; "velocity": the velocity command itself.
    robot_action: str = "target"
    target_xy: float = 0.10
    target_z: tuple[float, float] = (-0.10, 0.20)
    # The jaw's yaw from the object's x axis is target_yaw_offset + θ·target_yaw. A range of π/2
    # covers every jaw yaw (the jaw is symmetric under a half turn); the offset of π/4 centres it
    # between a box's two grasps (0° at θ = -0.5, 90° at θ = +0.5), so neither sits at the tanh
    # policy's saturated edge. With no offset the drill's 90° grasp needed θ = ±1 and no run
    # learnt it (CPU vanilla_rl: drill 0.04, test SR 0.81; with the offset 0.94 and 0.95).
    target_yaw: float = 1.5707963267948966
    target_yaw_offset: float = 0.7853981633974483
    # mover
    mover_area_low: tuple[float, float] = (0.25, -0.45)
    mover_area_high: tuple[float, float] = (0.55, 0.45)
    mover_yaw_rate: float = 0.75      # rad/s at speed ratio 1
    # A learned mover's `[x, y]`: "velocity" (SPEC §1: the plate's velocity over its speed bound)
    # or "heading" (a direction only; the plate always moves at its bound, as the scripted
    # patterns do). Learned movers with "velocity" drove the plate at 0.69-0.76 of the bound
    # against 0.99-1.00 for the scripted train patterns (docs/results/cpu_s23), so their robots
    # trained on slower plates than vanilla RL's at the same speed ratio. Scripted movers ignore it.
    mover_action: str = "velocity"
    # What a learned mover's action moves the plate by. "none": the action is the plate's velocity
    # (SPEC §1). "scripted": the action bends the slot's scripted train pattern, adding
    # mover_residual × the action to the pattern's own (the sum clipped to the speed bound), so the
    # adversary starts from vanilla RL's plates and can only learn to make them harder. Learned
    # movers from scratch stayed easier than the scripted plates through sessions 19-47, and every
    # share of the robot's environments given to them cost it success (docs/results/cpu_s47).
    # "steer": the same sum sets the plate's direction only, at the pattern's own speed, so the
    # bends cannot slow the training plates (with "scripted" a bend against the pattern does).
    mover_base: str = "none"
    mover_residual: float = 0.5
    speed_ratio_low: float = 0.0      # speed ratio sampled uniformly in (low, high]
    speed_ratio_high: float = 0.5
    test_rotation: bool = False       # Gaussian delta-yaw per step (test) instead of constant (train)
    # rewards (SPEC §1)
    reward: str = "ogar"              # "ogar" or "vanilla" for the robot
    mover_reward: str = "grasparl"    # "grasparl" (r2 = -P_dis + P_close) or "zero_sum" (r2 = -r1)
    # The grasparl mover's reward on the step the robot succeeds (SPEC §1: none, 0). Near the object
    # SPEC's r2 is negative every step (d12 < d_safe), so a mover without it gains when the episode
    # ends: the robot's success relieves it. Pool movers of open_pads runs moved the plate at 0.65-0.74
    # of the speed bound, against 0.99 for the scripted patterns, and the final robots beat them in
    # 97-99 % of episodes (docs/results/cpu_s19, mover_motion.py). Negative values charge the mover
    # for every grasp it allows: at -r_success, 3 M open_pads robots gained 0.04 above speed ratio
    # 0.5 and lost 0.014 below, and the movers were no faster. An error with the zero-sum mover.
    mover_r_success: float = 0.0
    # The grasparl mover's reward on the step the object falls off the plate (SPEC §1: none, 0).
    # With mover_r_success < 0 alone, a fall ends the game at no cost to the mover, so a mover that
    # plans far enough (mover_gamma near 1) could learn to shake the object off rather than keep it
    # from the gripper. Set both to one value and every episode that ends before the time limit is
    # the mover's loss. An error with the zero-sum mover, which already gets -p_out.
    mover_r_fell: float = 0.0
    r_success: float = 10.0
    p_out: float = -0.1
    w_dis: float = 1.0
    r_box: float = 0.1
    # When R_b is paid. "always": whenever the gripper centre is in the object's box (SPEC §1).
    # "open_or_holding": not while the gripper has been closed past its closing window without
    # holding the object. An L-shaped drill's box is mostly empty, and OGAR robots learnt to close
    # on air inside it and collect R_b until time-out (2 of 3 GraspARL seeds; docs/results/cpu_s12).
    r_box_mode: str = "always"
    # Where R_b is paid. "obb": the object's oriented bounding box (SPEC §1). "parts": the boxes the
    # object is made of (objects.reward_parts), which differs from the OBB only for the drill and
    # the mustard bottle: the drill's OBB is mostly free space above and beside its L.
    r_box_region: str = "obb"
    p_coll: float = -0.1
    collision_check: bool = True
    # Which collisions P_coll charges. "any": every robot-object touch other than a grasp (SPEC §1).
    # "open_pads": not the finger pads of an open gripper, so a robot can explore lowering its open
    # jaw beside or against the object; hand, arm and a closed gripper's pads are still charged,
    # and reported collisions stay SPEC's either way. With it all three seeds learnt the drill,
    # which SPEC's rule missed in two of three (docs/results/cpu_s14).
    # "gentle_pads": as "open_pads", but an open jaw's pads are charged while the object slides on
    # the plate (faster than pad_slide_max relative to the plate's surface under it): touching is
    # free, shoving is not. open_pads robots knocked twice as many objects off at speed ratios
    # above 0.5 as SPEC's rule (docs/results/cpu_s15).
    collision_rule: str = "any"
    pad_slide_max: float = 0.03       # m/s
    p_time: float = -0.005
    d_safe: float = 0.2
    lift_height: float = 0.05         # m above the object's initial height counts as success

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> "EnvConfig":
        d = dict(d or {})
        fields = {f.name: f for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - set(fields))
        if unknown:
            raise ValueError(f"unknown env config key(s): {', '.join(unknown)}")
        for k, v in d.items():
            if isinstance(fields[k].default, tuple):
                d[k] = tuple(float(x) for x in v)
        cfg = cls(**d)
        cfg.validate()
        return cfg

    def with_action_reading(self, env_meta: dict[str, Any] | None) -> "EnvConfig":
        """This config with a policy's action reading: the ACTION_KEYS of its `env` metadata
        (the rest, rewards and the like, does not change how it acts)."""
        d = {k: v for k, v in (env_meta or {}).items() if k in ACTION_KEYS}
        if not d:
            return self
        return EnvConfig.from_dict({**dataclasses.asdict(self), **d})

    def with_rewards(self, d: dict[str, Any] | None) -> "EnvConfig":
        """This config with the reward keys of `d` (a `[finetune.env]` table) changed; any other
        key is an error, as it would change the game the selected robot was trained in."""
        d = dict(d or {})
        other = sorted(set(d) - set(REWARD_KEYS))
        if other:  # the first: the orchestrator reports a config's first problem
            raise ValueError(f"{other[0]} is not a reward key; finetuning may change only {', '.join(REWARD_KEYS)}")
        return EnvConfig.from_dict({**dataclasses.asdict(self), **d}) if d else self

    def validate(self) -> None:
        if self.reward not in ("ogar", "vanilla"):
            raise ValueError(f"env.reward must be 'ogar' or 'vanilla', got {self.reward!r}")
        if self.r_box_mode not in ("always", "open_or_holding"):
            raise ValueError(f"env.r_box_mode must be 'always' or 'open_or_holding', got {self.r_box_mode!r}")
        if self.r_box_region not in ("obb", "parts"):
            raise ValueError(f"env.r_box_region must be 'obb' or 'parts', got {self.r_box_region!r}")
        if self.collision_rule not in ("any", "open_pads", "gentle_pads"):
            raise ValueError("env.collision_rule must be 'any', 'open_pads' or 'gentle_pads', "
                             f"got {self.collision_rule!r}")
        if not self.pad_slide_max > 0:
            raise ValueError("env.pad_slide_max must be positive")
        if self.grasp_settle_steps < 0:
            raise ValueError("env.grasp_settle_steps must be 0 or more")
        if self.robot_action not in ("target", "velocity"):
            raise ValueError(f"env.robot_action must be 'target' or 'velocity', got {self.robot_action!r}")
        if not self.target_xy > 0 or not self.target_z[0] < self.target_z[1]:
            raise ValueError("env.target_xy must be positive and env.target_z = [low, high] with low < high")
        if not 0 < self.target_yaw <= 3.2:
            raise ValueError("env.target_yaw must be in (0, 3.2] rad")
        if not -3.2 <= self.target_yaw_offset <= 3.2:
            raise ValueError("env.target_yaw_offset must be in [-3.2, 3.2] rad")
        if self.mover_action not in ("velocity", "heading"):
            raise ValueError(f"env.mover_action must be 'velocity' or 'heading', got {self.mover_action!r}")
        if self.mover_base not in ("none", "scripted", "steer"):
            raise ValueError(f"env.mover_base must be 'none', 'scripted' or 'steer', got {self.mover_base!r}")
        if not 0.0 < self.mover_residual <= 2.0:
            raise ValueError("env.mover_residual must be in (0, 2]")
        if self.mover_reward not in ("grasparl", "zero_sum"):
            raise ValueError(f"env.mover_reward must be 'grasparl' or 'zero_sum', got {self.mover_reward!r}")
        # the zero-sum mover already gets -r_success on the robot's success step and -p_out on a fall
        for key, already in (("mover_r_success", "-r_success"), ("mover_r_fell", "-p_out")):
            if self.mover_reward == "zero_sum" and getattr(self, key) != 0.0:
                raise ValueError(f"env.{key} applies to mover_reward = 'grasparl' only; "
                                 f"the zero-sum mover already gets {already}")
        if not 0.0 <= self.speed_ratio_low < self.speed_ratio_high <= 1.0:
            raise ValueError("env.speed_ratio_low/high must satisfy 0 <= low < high <= 1")
        if self.substeps < 1 or self.max_steps < 1 or self.control_dt <= 0:
            raise ValueError("env.substeps, env.max_steps and env.control_dt must be positive")
        if not (1 <= self.solver_iterations <= 100 and 1 <= self.ls_iterations <= 100):
            raise ValueError("env.solver_iterations and env.ls_iterations must be in [1, 100]")
        if not 0 <= self.max_contacts <= 1000:
            raise ValueError("env.max_contacts must be in [0, 1000] (0: every contact slot)")
        for lo, hi, name in ((self.robot_area_low, self.robot_area_high, "robot_area"),
                             (self.mover_area_low, self.mover_area_high, "mover_area")):
            if any(a >= b for a, b in zip(lo, hi)):
                raise ValueError(f"env.{name}_low must be below env.{name}_high")

    @property
    def physics_dt(self) -> float:
        return self.control_dt / self.substeps

    @property
    def physics(self) -> str:
        """The settings that decide the physics an episode meets, defaults included: evaluation
        units and training states record it, so that a unit or run of an earlier default is not
        reused or resumed as if it were today's (`grasparl eval --resume`, `train --resume`)."""
        keys = ("control_dt", "substeps", "solver_iterations", "ls_iterations", "max_contacts")
        return " ".join(f"{k}={getattr(self, k)}" for k in keys)


def speed_interval(k: int) -> tuple[float, float]:
    """The k-th of the ten speed-ratio intervals (0, 0.1], (0.1, 0.2] … (0.9, 1.0] (k = 1..10)."""
    if not 1 <= k <= 10:
        raise ValueError(f"speed interval must be 1..10, got {k}")
    return (k - 1) / 10.0, k / 10.0
