"""The learners on small tasks with known answers (no physics): PPO and A2C improve, the
recurrent replay reproduces the rollout's log-probabilities, parameters round-trip."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jax_env import learner
from jax_env.learner import LearnerConfig, Segment

OBS, ACT, B, T = 3, 2, 64, 8


def _rollout(st, carry, key, episode_len: int = 1):
    """Reward -|a - target(obs)|^2 with target = 0.6 * obs[:2]; episodes of `episode_len` steps."""
    k_obs, k_act = jax.random.split(key)
    obs = jax.random.uniform(k_obs, (T, B, OBS), minval=-1, maxval=1)
    t = jnp.arange(T)
    done_prev = jnp.broadcast_to(((t % episode_len) == 0)[:, None], (T, B))
    term = jnp.broadcast_to(((t % episode_len) == episode_len - 1)[:, None], (T, B))
    carry0 = carry

    def step(c, x):
        o, d, k = x
        c, out = learner.act(st, c, o, d, k)
        return c, out

    carry, out = jax.lax.scan(step, carry, (obs, done_prev, jax.random.split(k_act, T)))
    reward = -jnp.sum((out["action"] - 0.6 * obs[..., :ACT]) ** 2, -1)
    seg = Segment(obs=obs, done_prev=done_prev, raw=out["raw"], logp=out["logp"], value=out["value"],
                  reward=reward, terminated=term, truncated=jnp.zeros((T, B), bool), carry0=carry0,
                  bootstrap=jnp.zeros(B))
    return carry, seg


@pytest.mark.parametrize("algo, network, lr", [("ppo", "lstm", 3e-3), ("ppo", "mlp", 3e-3), ("a2c", "mlp", 5e-4)])
def test_learner_improves_on_a_contextual_task(algo, network, lr):
    cfg = LearnerConfig(algo=algo, network=network, hidden=(64, 64), lstm_units=32,
                        learning_rate=lr, ent_coef=0.0)
    st = learner.init(jax.random.key(0), cfg, OBS, ACT)
    carry = learner.init_carry(cfg, OBS, B)

    @jax.jit
    def it(st, carry, key):
        k1, k2 = jax.random.split(key)
        carry, seg = _rollout(st, carry, k1)
        st, m = learner.update(st, seg, k2, 0.99)
        return st, carry, seg.reward.mean(), m

    rewards = []
    for i in range(80):
        st, carry, r, m = it(st, carry, jax.random.key(i + 1))
        rewards.append(float(r))
        assert np.isfinite(float(m["policy_loss"])) and np.isfinite(float(m["value_loss"]))
    first, last = np.mean(rewards[:5]), np.mean(rewards[-5:])
    assert last > first + 0.1 and last > -0.12, (first, last)


def test_recurrent_replay_reproduces_rollout_log_probs():
    cfg = LearnerConfig(network="lstm", hidden=(32,), lstm_units=16)
    st = learner.init(jax.random.key(1), cfg, OBS, ACT)
    carry = learner.init_carry(cfg, OBS, B)
    carry = jax.tree.map(lambda c: c + 0.3, carry)  # a non-trivial carry at the segment start
    _, seg = _rollout(st, carry, jax.random.key(2), episode_len=3)
    dp, v = learner._replay(st, st.params, seg)
    np.testing.assert_allclose(np.asarray(st.dist.log_prob(dp, seg.raw)), np.asarray(seg.logp), atol=1e-4)
    np.testing.assert_allclose(np.asarray(v), np.asarray(seg.value), atol=1e-5)


def test_parameters_round_trip_and_mismatches_are_errors():
    cfg = LearnerConfig(network="mlp", hidden=(16,))
    st = learner.init(jax.random.key(3), cfg, OBS, ACT)
    flat = learner.flat_params(st.params)
    st2 = learner.load_flat(learner.init(jax.random.key(4), cfg, OBS, ACT), {k: np.asarray(v) for k, v in flat.items()})
    for k, v in learner.flat_params(st2.params).items():
        np.testing.assert_array_equal(np.asarray(v), np.asarray(flat[k]))
    bad = dict(flat)
    bad["pi_out/kernel"] = np.zeros((3, 3))
    with pytest.raises(ValueError, match="pi_out/kernel"):
        learner.load_flat(st, bad)
    with pytest.raises(ValueError, match="unknown learner config key"):
        LearnerConfig.from_dict({"lr": 1e-3})


def test_learning_rate_can_be_set_between_updates():
    cfg = LearnerConfig(network="mlp", hidden=(16,))
    st = learner.set_learning_rate(learner.init(jax.random.key(5), cfg, OBS, ACT), 1e-4)
    assert float(st.opt_state[1].hyperparams["learning_rate"]) == pytest.approx(1e-4)
