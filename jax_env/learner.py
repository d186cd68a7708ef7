"""The learners of both agents: PPO, or A2C (the synchronous form of the paper's A3C), over
flax networks with a recurrent core (LSTM, as the paper's policies) or an MLP over a short
observation history; brax's tanh-Gaussian action distribution, GAE and running observation
statistics. Everything is a pure function over pytrees; a segment of experience is
`[T, B, ...]` (time major), each agent has its own discount.

    cfg = LearnerConfig()
    st = init(key, cfg, obs_dim, act_dim)
    carry = init_carry(cfg, obs_dim, batch)
    carry, out = act(st, carry, obs, done_prev, key)            # out: action, raw, logp, value
    st, metrics = update(st, segment, key, discount)            # segment: Segment
"""

from __future__ import annotations

import dataclasses
from typing import Any

import flax.linen as nn
import jax
import jax.numpy as jnp
import optax
from brax.training import distribution
from brax.training.acme import running_statistics
from brax.training.agents.ppo.losses import compute_gae
from flax import struct


@dataclasses.dataclass(frozen=True)
class LearnerConfig:
    algo: str = "ppo"              # "ppo" or "a2c"
    network: str = "lstm"          # "lstm" or "mlp" (over the last `history` observations)
    hidden: tuple[int, ...] = (256, 256)
    lstm_units: int = 128
    history: int = 4
    learning_rate: float = 1e-3
    clip: float = 0.2
    vf_coef: float = 0.5
    ent_coef: float = 1e-3
    gae_lambda: float = 0.95
    epochs: int = 4                # PPO passes over a segment (A2C: 1)
    minibatches: int = 4           # split over environments, whole sequences each
    max_grad_norm: float = 0.5
    normalize_obs: bool = True

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> "LearnerConfig":
        d = dict(d or {})
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"unknown learner config key(s): {', '.join(unknown)}")
        if "hidden" in d:
            d["hidden"] = tuple(int(x) for x in d["hidden"])
        c = cls(**d)
        if c.algo not in ("ppo", "a2c"):
            raise ValueError(f"learner.algo must be 'ppo' or 'a2c', got {c.algo!r}")
        if c.network not in ("lstm", "mlp"):
            raise ValueError(f"learner.network must be 'lstm' or 'mlp', got {c.network!r}")
        if c.epochs < 1 or c.minibatches < 1 or c.history < 1 or not c.learning_rate > 0:
            raise ValueError("learner.epochs, minibatches, history and learning_rate must be positive")
        return c


class Network(nn.Module):
    """Policy and value heads over a shared core; `carry` is the LSTM state or the history.
    Three parts, so that a replayed segment runs only the recurrence step by step: `encode`
    (the LSTM's input embedding) and `heads` are applied to all `T x B` rows at once."""
    act_dim: int
    cfg: LearnerConfig

    def setup(self) -> None:
        c = self.cfg
        if c.network == "lstm":
            self.embed = nn.Dense(c.hidden[0])
            self.lstm = nn.OptimizedLSTMCell(c.lstm_units)
        self.pi = [nn.Dense(h) for h in c.hidden]      # parameters pi_0, pi_1, ...
        self.v = [nn.Dense(h) for h in c.hidden]
        self.pi_out = nn.Dense(2 * self.act_dim, kernel_init=nn.initializers.orthogonal(0.01))
        self.v_out = nn.Dense(1)

    def encode(self, obs: jax.Array) -> jax.Array:
        return nn.tanh(self.embed(obs)) if self.cfg.network == "lstm" else obs

    def recur(self, carry: Any, x: jax.Array) -> tuple[Any, jax.Array]:
        if self.cfg.network == "lstm":
            return self.lstm(carry, x)
        carry = jnp.concatenate([carry[..., 1:, :], x[..., None, :]], axis=-2)
        return carry, carry.reshape(carry.shape[:-2] + (-1,))

    def heads(self, x: jax.Array) -> tuple[jax.Array, jax.Array]:
        pi, v = x, x
        for dense in self.pi:
            pi = nn.tanh(dense(pi))
        for dense in self.v:
            v = nn.tanh(dense(v))
        return self.pi_out(pi), self.v_out(v)[..., 0]

    def __call__(self, carry: Any, obs: jax.Array) -> tuple[Any, jax.Array, jax.Array]:
        carry, x = self.recur(carry, self.encode(obs))
        dist, value = self.heads(x)
        return carry, dist, value


@struct.dataclass
class LearnerState:
    params: Any
    opt_state: Any
    norm: running_statistics.RunningStatisticsState
    step: jax.Array
    net: Network = struct.field(pytree_node=False)
    opt: Any = struct.field(pytree_node=False)
    dist: Any = struct.field(pytree_node=False)
    cfg: LearnerConfig = struct.field(pytree_node=False)


@struct.dataclass
class Segment:
    """`T` steps of `B` environments for one agent."""
    obs: jax.Array          # [T, B, obs]
    done_prev: jax.Array    # [T, B] the step starts a new episode (carry reset before it)
    raw: jax.Array          # [T, B, act] pre-tanh actions
    logp: jax.Array         # [T, B]
    value: jax.Array        # [T, B]
    reward: jax.Array       # [T, B]
    terminated: jax.Array   # [T, B]
    truncated: jax.Array    # [T, B]
    carry0: Any             # network carry before the first step, [B, ...]
    bootstrap: jax.Array    # [B] value after the last step


def init_carry(cfg: LearnerConfig, obs_dim: int, batch: int) -> Any:
    if cfg.network == "lstm":
        z = jnp.zeros((batch, cfg.lstm_units))
        return (z, z)
    return jnp.zeros((batch, cfg.history, obs_dim))


def _reset(carry: Any, done: jax.Array) -> Any:
    return jax.tree.map(lambda c: jnp.where(done.reshape(done.shape + (1,) * (c.ndim - 1)), 0.0, c), carry)


def init(key: jax.Array, cfg: LearnerConfig, obs_dim: int, act_dim: int, learning_rate: Any = None) -> LearnerState:
    net = Network(act_dim=act_dim, cfg=cfg)
    params = net.init(key, init_carry(cfg, obs_dim, 1), jnp.zeros((1, obs_dim)))["params"]
    # a strongly typed array, so the state's types never change under jit (no recompilation)
    lr = jnp.asarray(cfg.learning_rate if learning_rate is None else learning_rate, jnp.float32)
    # the learning rate is a hyperparameter of the optimiser state, so the orchestrator's
    # schedule can set it between updates without recompiling
    opt = optax.chain(optax.clip_by_global_norm(cfg.max_grad_norm),
                      optax.inject_hyperparams(optax.adam)(learning_rate=lr))
    return LearnerState(params=params, opt_state=opt.init(params),
                        norm=running_statistics.init_state(jnp.zeros(obs_dim)), step=jnp.asarray(0),
                        net=net, opt=opt, dist=distribution.NormalTanhDistribution(event_size=act_dim), cfg=cfg)


def set_learning_rate(st: LearnerState, lr: float) -> LearnerState:
    opt_state = st.opt_state
    opt_state[1].hyperparams["learning_rate"] = jnp.asarray(lr, jnp.float32)
    return st.replace(opt_state=opt_state)


def _norm(st: LearnerState, obs: jax.Array) -> jax.Array:
    return running_statistics.normalize(obs, st.norm, max_abs_value=10.0) if st.cfg.normalize_obs else obs


def act(st: LearnerState, carry: Any, obs: jax.Array, done_prev: jax.Array, key: jax.Array,
        deterministic: bool = False) -> tuple[Any, dict[str, jax.Array]]:
    """One step for a batch: carry reset where an episode starts, then sample an action."""
    carry = _reset(carry, done_prev)
    carry, dp, value = st.net.apply({"params": st.params}, carry, _norm(st, obs))
    if deterministic:
        raw = st.dist.create_dist(dp).loc
    else:
        raw = st.dist.sample_no_postprocessing(dp, key)
    return carry, {"action": st.dist.postprocess(raw), "raw": raw, "logp": st.dist.log_prob(dp, raw),
                   "value": value}


def _replay(st: LearnerState, params: Any, seg: Segment) -> tuple[jax.Array, jax.Array]:
    """Distribution parameters and values of a segment, re-run from its initial carry: the
    recurrence in a scan, the embedding and heads over the whole `[T, B]` block (large matmuls
    instead of T small ones, forward and backward)."""
    variables = {"params": params}
    x = st.net.apply(variables, _norm(st, seg.obs), method=Network.encode)

    def step(carry, xs):
        x_t, done = xs
        return st.net.apply(variables, _reset(carry, done), x_t, method=Network.recur)

    _, h = jax.lax.scan(step, seg.carry0, (x, seg.done_prev))
    return st.net.apply(variables, h, method=Network.heads)


def _loss(params: Any, st: LearnerState, seg: Segment, adv: jax.Array, target: jax.Array, key: jax.Array):
    cfg = st.cfg
    dp, v = _replay(st, params, seg)
    logp = st.dist.log_prob(dp, seg.raw)
    adv_n = (adv - adv.mean()) / (adv.std() + 1e-8)
    if cfg.algo == "ppo":
        # the log-ratio is bounded before exp: a sample far in the old tail can give exp(> 88) =
        # inf, and inf * a negative advantage makes the loss -inf and the update NaN
        ratio = jnp.exp(jnp.clip(logp - seg.logp, -20.0, 20.0))
        pg = -jnp.mean(jnp.minimum(ratio * adv_n, jnp.clip(ratio, 1 - cfg.clip, 1 + cfg.clip) * adv_n))
    else:
        pg = -jnp.mean(logp * adv_n)
    v_loss = 0.5 * jnp.mean((v - target) ** 2)
    ent = jnp.mean(st.dist.entropy(dp, key))
    total = pg + cfg.vf_coef * v_loss - cfg.ent_coef * ent
    return total, {"policy_loss": pg, "value_loss": v_loss, "entropy": ent,
                   "approx_kl": jnp.mean(seg.logp - logp)}


def update(st: LearnerState, seg: Segment, key: jax.Array, discount: float | jax.Array) -> tuple[LearnerState, dict]:
    """One learner update on a segment: GAE with this agent's discount, then PPO epochs over
    minibatches of environments (A2C: one pass, no clipping); observation statistics last."""
    cfg = st.cfg
    target, adv = compute_gae(truncation=seg.truncated.astype(jnp.float32),
                              termination=seg.terminated.astype(jnp.float32), rewards=seg.reward,
                              values=seg.value, bootstrap_value=seg.bootstrap, lambda_=cfg.gae_lambda,
                              discount=discount)
    B = seg.obs.shape[1]
    n_mb = cfg.minibatches if B % cfg.minibatches == 0 else 1
    epochs = cfg.epochs if cfg.algo == "ppo" else 1
    grad_fn = jax.grad(_loss, has_aux=True)

    def epoch(carry, k):
        params, opt_state = carry
        k_perm, k_ent = jax.random.split(k)
        perm = jax.random.permutation(k_perm, B).reshape(n_mb, B // n_mb)

        def minibatch(c, idx):
            params, opt_state = c
            take = lambda x: jnp.take(x, idx, axis=1)
            mb = seg.replace(**{f: jax.tree.map(take, getattr(seg, f)) for f in
                                ("obs", "done_prev", "raw", "logp", "value", "reward", "terminated", "truncated")},
                             carry0=jax.tree.map(lambda x: x[idx], seg.carry0), bootstrap=seg.bootstrap[idx])
            g, m = grad_fn(params, st, mb, take(adv), take(target), k_ent)
            upd, opt_state = st.opt.update(g, opt_state, params)
            return (optax.apply_updates(params, upd), opt_state), m

        (params, opt_state), m = jax.lax.scan(minibatch, (params, opt_state), perm)
        return (params, opt_state), m

    (params, opt_state), m = jax.lax.scan(epoch, (st.params, st.opt_state), jax.random.split(key, epochs))
    norm = running_statistics.update(st.norm, seg.obs.reshape(-1, seg.obs.shape[-1])) if cfg.normalize_obs else st.norm
    metrics = jax.tree.map(lambda x: x[-1].mean(), m)
    metrics["value_target_mean"] = target.mean()
    return st.replace(params=params, opt_state=opt_state, norm=norm, step=st.step + 1), metrics


def _name(path: tuple) -> str:
    return "/".join(p.key for p in path)


def flat_params(params: Any) -> dict[str, jax.Array]:
    """A parameter tree as a flat name -> array map (what crosses to Rust and into
    safetensors); names join the module path with '/', e.g. `cell/hi/kernel`."""
    return {_name(path): leaf for path, leaf in jax.tree_util.tree_flatten_with_path(params)[0]}


def load_flat(st: LearnerState, flat: dict[str, Any]) -> LearnerState:
    """The inverse of `flat_params`; names and shapes must match exactly."""
    leaves, treedef = jax.tree_util.tree_flatten_with_path(st.params)
    new = []
    for path, leaf in leaves:
        name = _name(path)
        if name not in flat:
            raise ValueError(f"parameter {name!r} missing")
        arr = jnp.asarray(flat[name], leaf.dtype)
        if arr.shape != leaf.shape:
            raise ValueError(f"parameter {name!r} has shape {arr.shape}, expected {leaf.shape}")
        new.append(arr)
    extra = sorted(set(flat) - {_name(path) for path, _ in leaves})
    if extra:
        raise ValueError(f"unexpected parameter(s) {extra}")
    return st.replace(params=jax.tree_util.tree_unflatten(treedef, new))
