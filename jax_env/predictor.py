"""DGRMA's motion predictor: an LSTM over the object's last poses, trained on the line, sine
and circle movers only (the training patterns), predicting its pose 1 s and 2 s ahead.

    grasparl train predictor --out runs/predictor

Inputs: the last `HISTORY` poses sampled at 5 Hz, each relative to the newest (dx, dy, dyaw),
scaled; outputs: the displacement (dx, dy, dyaw) at +1 s and +2 s. Weights go to a safetensors
file with a JSON index (shapes, scales, horizons) that the Rust controller loads
(`baselines/src/lstm.rs`). As in DGRMA's code: 100 units, 5 poses at 5 Hz, speeds of 1-5 cm/s.
"""

from __future__ import annotations

import json
import pathlib
import time
from typing import Any

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import movers
from .files import write_atomic
from .learner import flat_params
from .config import EnvConfig, TRAIN_PATTERNS

HISTORY = 5
SAMPLE_EVERY = 4          # control steps of 0.05 s: 5 Hz
HORIZONS = (1.0, 2.0)     # s
POS_SCALE = 10.0          # 10 cm -> 1
UNITS = 100
SPEED_RATIO = (0.066, 0.34)   # 1-5 cm/s at 0.15 m/s per unit ratio


class Predictor(nn.Module):
    units: int = UNITS

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:   # x [T, 3] -> [6]
        cell = nn.LSTMCell(self.units, name="cell")
        carry = cell.initialize_carry(jax.random.key(0), x[0].shape)
        for t in range(x.shape[0]):
            carry, h = cell(carry, x[t])
        return nn.Dense(3 * len(HORIZONS), name="head")(h)


def _wrap(a):
    return jnp.mod(a + jnp.pi, 2 * jnp.pi) - jnp.pi


def windows(poses: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Input histories and targets from one episode's poses [T, 3] (control rate)."""
    s = poses[::SAMPLE_EVERY]
    ahead = [int(round(h / (SAMPLE_EVERY * 0.05))) for h in HORIZONS]
    n = s.shape[0] - HISTORY - max(ahead) + 1
    idx = jnp.arange(n)[:, None] + jnp.arange(HISTORY)[None]
    hist = s[idx]                                         # [n, H, 3]
    last = hist[:, -1:]
    rel = (hist - last).at[..., 2].set(_wrap(hist[..., 2] - last[..., 2]))
    x = rel * jnp.array([POS_SCALE, POS_SCALE, 1.0])
    ys = []
    for a in ahead:
        fut = s[jnp.arange(n) + HISTORY - 1 + a]
        d = fut - last[:, 0]
        ys.append(d.at[:, 2].set(_wrap(d[:, 2])) * jnp.array([POS_SCALE, POS_SCALE, 1.0]))
    return x, jnp.concatenate(ys, 1)


def dataset(key: jax.Array, episodes: int, cfg: EnvConfig) -> tuple[jax.Array, jax.Array]:
    pats = jnp.asarray([movers.PATTERN_ID[p] for p in TRAIN_PATTERNS], jnp.int32)

    def one(k):
        k0, k1, k2 = jax.random.split(k, 3)
        pat = pats[jax.random.randint(k0, (), 0, pats.shape[0])]
        ratio = jax.random.uniform(k1, minval=SPEED_RATIO[0], maxval=SPEED_RATIO[1])
        poses, _, _ = movers.kinematic_rollout(cfg, pat, ratio, k2)
        return windows(poses)

    x, y = jax.jit(jax.vmap(one))(jax.random.split(key, episodes))
    return x.reshape(-1, HISTORY, 3), y.reshape(-1, 3 * len(HORIZONS))


def train(out: str, steps: int = 3000, episodes: int = 1536, batch: int = 512, seed: int = 0) -> dict[str, Any]:
    from safetensors.numpy import save

    cfg = EnvConfig()
    t0 = time.perf_counter()
    key = jax.random.key(seed)
    k_data, k_val, k_init, k_batch = jax.random.split(key, 4)
    x, y = dataset(k_data, episodes, cfg)
    xv, yv = dataset(k_val, 256, cfg)
    model = Predictor()
    params = model.init(k_init, x[0])["params"]
    opt = optax.adam(optax.cosine_decay_schedule(1e-3, steps))
    state = opt.init(params)
    apply = jax.vmap(lambda p, xi: model.apply({"params": p}, xi), in_axes=(None, 0))

    def loss_fn(p, xb, yb):
        return jnp.mean((apply(p, xb) - yb) ** 2)

    @jax.jit
    def update(p, s, k):
        i = jax.random.randint(k, (batch,), 0, x.shape[0])
        loss, g = jax.value_and_grad(loss_fn)(p, x[i], y[i])
        upd, s = opt.update(g, s, p)
        return optax.apply_updates(p, upd), s, loss

    def body(carry, k):
        p, s = carry
        p, s, loss = update(p, s, k)
        return (p, s), loss

    (params, state), losses = jax.lax.scan(body, (params, state), jax.random.split(k_batch, steps))
    pred = apply(params, xv)
    err = lambda a, b, k: float(jnp.mean(jnp.linalg.norm((a - b)[:, 3 * k:3 * k + 2], axis=1)) / POS_SCALE)
    # constant-velocity extrapolation from the last two samples, for comparison
    v = (xv[:, -1, :2] - xv[:, -2, :2]) / (SAMPLE_EVERY * 0.05)
    cv = jnp.concatenate([jnp.concatenate([v * h, jnp.zeros((v.shape[0], 1))], 1) for h in HORIZONS], 1)
    metrics = {"steps": steps, "samples": int(x.shape[0]), "final_loss": float(losses[-1]),
               "val_error_1s_m": err(pred, yv, 0), "val_error_2s_m": err(pred, yv, 1),
               "const_velocity_error_1s_m": err(cv, yv, 0), "const_velocity_error_2s_m": err(cv, yv, 1),
               "wall_s": time.perf_counter() - t0}
    outdir = pathlib.Path(out)
    tensors = {k: np.asarray(v, np.float32) for k, v in flat_params(params).items()}
    write_atomic(outdir / "predictor.safetensors", save(tensors))
    index = {"format": "grasparl-lstm-predictor/1", "history": HISTORY, "sample_dt": SAMPLE_EVERY * 0.05,
             "horizons": list(HORIZONS), "pos_scale": POS_SCALE, "units": UNITS,
             "tensors": {k: list(v.shape) for k, v in tensors.items()},
             "trained_on": list(TRAIN_PATTERNS), "speed_ratio": list(SPEED_RATIO), "metrics": metrics}
    write_atomic(outdir / "predictor.json", json.dumps(index, indent=1).encode())
    return metrics


def forward_numpy(tensors: dict[str, np.ndarray], x: np.ndarray) -> np.ndarray:
    """Reference forward pass in numpy (what the Rust controller computes)."""
    sig = lambda z: 1 / (1 + np.exp(-z))
    H = tensors["cell/hi/kernel"].shape[0]
    h, c = np.zeros(H), np.zeros(H)
    for t in range(x.shape[0]):
        g = {k: x[t] @ tensors[f"cell/i{k}/kernel"] + h @ tensors[f"cell/h{k}/kernel"] + tensors[f"cell/h{k}/bias"]
             for k in "ifgo"}
        c = sig(g["f"]) * c + sig(g["i"]) * np.tanh(g["g"])
        h = sig(g["o"]) * np.tanh(c)
    return h @ tensors["head/kernel"] + tensors["head/bias"]
