"""Figures of the environment for the docs (matplotlib, headless)."""

from __future__ import annotations

import io
import os
import pathlib
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from . import movers
from .config import EnvConfig, PATTERNS
from .env import Env
from .files import write_atomic
from .scene import PLATE_BASE, Layout


def _save(fig: Any, out: str | os.PathLike) -> pathlib.Path:
    """Writes a matplotlib figure atomically, in the format of the file's suffix."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=110, format=pathlib.Path(out).suffix.lstrip(".") or "png")
    plt.close(fig)
    return write_atomic(out, buf.getvalue())


def pattern_tracks(env: Env, pattern: str, episodes: int, seed: int, ratio=(0.3, 0.5)) -> np.ndarray:
    """Plate (x, y) over one full episode per slot, executed in the physics, robot idle."""
    cells = env.cells(episodes, obj=-1, pattern=movers.PATTERN_ID[pattern], ratio=ratio)
    s = env.reset(jax.random.key(seed), cells=cells)
    idle = jnp.zeros((episodes, 5)).at[:, 4].set(1.0)  # hold still, gripper open
    xy = [np.asarray(s.game.qpos[:, Layout.plate_q][:, :2])]
    for _ in range(env.cfg.max_steps - 1):
        s = env.step(s, idle)
        xy.append(np.asarray(s.game.qpos[:, Layout.plate_q][:, :2]))
    return np.stack(xy, 1) + PLATE_BASE


EXAMPLE_TRAJECTORY = pathlib.Path(__file__).parent.parent / "configs" / "trajectories" / "figure_eight.csv"


def patterns_figure(out: str | os.PathLike, episodes: int = 6, seed: int = 0) -> pathlib.Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trajs = [str(EXAMPLE_TRAJECTORY)] if EXAMPLE_TRAJECTORY.is_file() else []
    env = Env(EnvConfig(), backend="native", trajectories=trajs)
    pats = [p for p in PATTERNS if p != "trajectory" or trajs]
    lo, hi = np.asarray(env.cfg.mover_area_low), np.asarray(env.cfg.mover_area_high)
    fig, axes = plt.subplots(2, 4, figsize=(13, 4.6), sharex=True, sharey=True)
    axes = axes.ravel()
    for ax in axes[len(pats):]:
        ax.axis("off")
    for ax, p in zip(axes, pats):
        # a user trajectory is followed exactly at full speed ratio; other patterns at 0.3-0.5
        tracks = pattern_tracks(env, p, 1 if p == "trajectory" else episodes, seed,
                                ratio=(0.9, 1.0) if p == "trajectory" else (0.3, 0.5))
        for k, tr in enumerate(tracks):
            ax.plot(tr[:, 1], tr[:, 0], lw=1.2, color=f"C{k}")
            ax.plot(tr[0, 1], tr[0, 0], "o", ms=3, color=f"C{k}")
        ax.add_patch(plt.Rectangle((lo[1], lo[0]), hi[1] - lo[1], hi[0] - lo[0], fill=False, ls="--", color="0.5"))
        title = "trajectory (figure_eight.csv)" if p == "trajectory" else p.replace("_", " ")
        ax.set_title(title, fontsize=10)
        ax.set_xlim(-0.5, 0.5)
        ax.set_ylim(0.2, 0.6)
        ax.set_aspect("equal")
    for ax in axes[4:]:
        ax.set_xlabel("y (m)")
    for ax in axes[::4]:
        ax.set_ylabel("x (m) from robot base")
    fig.suptitle(f"Plate trajectories of the scripted movers (top view, {episodes} episodes each, "
                 f"speed ratio 0.3-0.5, dots = start, dashed = mover area), executed in the physics", fontsize=10)
    return _save(fig, out)


def read_curve(run: str | os.PathLike, metric: str = "test", window: int = 8) -> dict:
    """The `monitor` events of a run's metrics.jsonl: test-pattern success rate (mean over the
    run's seeds) against env steps per seed, with the device and wall time. `metric="train"`:
    the training episodes' success rate instead (episode-weighted over `window` iterations)."""
    path = pathlib.Path(run) / "metrics.jsonl"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no metrics (is {run} a training run folder?)")
    import json

    events = list(map(json.loads, path.read_text().splitlines()))
    if metric == "train":
        its = [e for e in events if "event" not in e and "success_rate" in e]
        if not its:
            raise ValueError(f"{path}: no training iterations")
        chunks = [its[i:i + window] for i in range(0, len(its), window)]
        sr = [sum(np.dot(e["success_rate"], e["episodes"]) for e in c) / max(1.0, sum(np.sum(e["episodes"]) for e in c))
              for c in chunks]
        return {"env_steps": np.array([c[-1]["env_steps"] for c in chunks]), "success": np.array(sr),
                "phase": [c[-1]["phase"] for c in chunks], "wall_s": its[-1]["wall_s"],
                "device": _device_of(pathlib.Path(run))}
    if metric != "test":
        raise ValueError(f"metric must be 'test' or 'train', got {metric!r}")
    mon = [e for e in events if e.get("event") == "monitor"]
    if not mon:
        raise ValueError(f"{path}: no monitor events (set [monitor] every > 0 in the config)")
    return {"env_steps": np.array([e["env_steps"] for e in mon]),
            "success": np.array([np.mean(e["test_success_rate"]) for e in mon]),
            "phase": [e["phase"] for e in mon], "wall_s": mon[-1]["wall_s"],
            "device": " + ".join(dict.fromkeys(e.get("device", "?") for e in mon)), "episodes": mon[-1]["episodes"],
            "patterns": list(mon[-1]["by_pattern"]), "speed_ratio": mon[-1]["speed_ratio"]}


def _device_of(run: pathlib.Path) -> str:
    """The device of a finished run (its summary.json; iteration lines do not carry it), else "?"."""
    import json

    try:
        return json.loads((run / "summary.json").read_text()).get("device", "?")
    except (OSError, ValueError):
        return "?"


def curves_figure(runs: list[tuple[str, str]], out: str | os.PathLike, metric: str = "test") -> pathlib.Path:
    """Success rate against env steps, one line per (label, run folder): on the test patterns
    (the monitor's evaluations) or, `metric="train"`, of the training episodes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    curves = [(label, read_curve(run, metric)) for label, run in runs]
    for k, (label, c) in enumerate(curves):
        ax.plot(c["env_steps"] / 1e6, c["success"], "-o", ms=3, color=f"C{k}",
                label=f"{label} ({c['wall_s'] / 60:.1f} min on {c['device']})")
        ft = [i for i, p in enumerate(c["phase"]) if p == "finetune"]
        if ft:  # where finetuning starts: the training phase's last point (its end), if logged
            ax.axvline(c["env_steps"][max(ft[0] - 1, 0)] / 1e6, color=f"C{k}", ls=":", lw=0.8)
    c0 = curves[0][1]
    ax.set_xlabel("environment steps per seed (millions)")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    # below the axes: the curves fill the panel from the lower left to the upper right
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False)
    if metric == "train":
        ax.set_title("Training episodes (each run's own movers), success rate per 8 iterations", fontsize=9)
    else:
        ax.set_title(f"Test patterns ({', '.join(p.replace('_', ' ') for p in c0['patterns'])}), speed ratio "
                     f"{c0['speed_ratio'][0]:g}-{c0['speed_ratio'][1]:g},\n{c0['episodes']} first episodes "
                     f"over 6 objects", fontsize=9)
    return _save(fig, out)
