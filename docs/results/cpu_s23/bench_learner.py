"""Session 23: the learner update before and after the replay change of 5a3eb48 (embedding and
heads over the whole [T, B] block, only the LSTM step by step), in one process, alternating.

    git show 9cd06e7:jax_env/learner.py > /tmp/learner_old.py
    .venv/bin/python docs/results/cpu_s23/bench_learner.py 256   # environments per segment

Prints, per network (robot LSTM, mover LSTM, MLP): whether init and replay agree, the largest
parameter difference after one update, compile times and the median update time of each."""
import importlib.util, sys, time
import jax_env  # CPU flags
import jax, jax.numpy as jnp, numpy as np
from jax_env import learner as new
spec = importlib.util.spec_from_file_location("learner_old", "/tmp/learner_old.py")
old = importlib.util.module_from_spec(spec); sys.modules["learner_old"] = old; spec.loader.exec_module(old)

T, B, OBS, ACT = 32, int(sys.argv[1]) if len(sys.argv) > 1 else 256, 60, 5
def seg_for(mod, cfg, key):
    ks = jax.random.split(key, 8)
    return mod.Segment(obs=jax.random.normal(ks[0], (T, B, OBS)), done_prev=jax.random.bernoulli(ks[1], 0.05, (T, B)),
        raw=jax.random.normal(ks[2], (T, B, ACT)), logp=-jnp.abs(jax.random.normal(ks[3], (T, B))) - 3,
        value=jax.random.normal(ks[4], (T, B)), reward=jax.random.normal(ks[5], (T, B)),
        terminated=jax.random.bernoulli(ks[6], 0.02, (T, B)), truncated=jnp.zeros((T, B), bool),
        carry0=jax.tree.map(lambda z: z + 0.1, mod.init_carry(cfg, OBS, B)), bootstrap=jnp.zeros(B))
for net, hidden, units in (("lstm", (256, 256), 128), ("lstm", (128, 128), 64), ("mlp", (64,), 0)):
    res = {}
    for name, mod in (("old", old), ("new", new)):
        cfg = mod.LearnerConfig(network=net, hidden=hidden, lstm_units=units or 128, ent_coef=0.01, learning_rate=3e-4)
        st = mod.init(jax.random.PRNGKey(0), cfg, OBS, ACT)
        seg = seg_for(mod, cfg, jax.random.PRNGKey(1))
        rep = jax.jit(lambda st, seg: mod._replay(st, st.params, seg))(st, seg)
        up = jax.jit(mod.update)
        t0 = time.perf_counter(); st2, m = up(st, seg, jax.random.PRNGKey(2), 0.9); jax.block_until_ready(st2.params); tc = time.perf_counter() - t0
        res[name] = (st, rep, st2, m, up, seg, tc)
    so, sn = res["old"][0], res["new"][0]
    same_init = jax.tree.all(jax.tree.map(lambda a, b: bool(jnp.array_equal(a, b)), so.params, sn.params))
    assert jax.tree.structure(so.params) == jax.tree.structure(sn.params)
    drep = max(float(jnp.max(jnp.abs(a - b))) for a, b in zip(res["old"][1], res["new"][1]))
    dpar = max(jax.tree.leaves(jax.tree.map(lambda a, b: float(jnp.max(jnp.abs(a - b))), res["old"][2].params, res["new"][2].params)))
    times = {"old": [], "new": []}
    for rep_i in range(4):
        for name in ("old", "new"):
            st, _, _, _, up, seg, _ = res[name]
            t0 = time.perf_counter(); st2, m = up(st, seg, jax.random.PRNGKey(3 + rep_i), 0.9); jax.block_until_ready(st2.params)
            times[name].append(time.perf_counter() - t0)
    mo, mn = (np.median(times[k]) for k in ("old", "new"))
    print(f"{net} {hidden} {units}: init equal {same_init}, replay max|d| {drep:.2e}, params after update max|d| {dpar:.2e}; "
          f"compile old {res['old'][6]:.1f}s new {res['new'][6]:.1f}s; update median old {mo:.3f}s new {mn:.3f}s ratio {mo/mn:.2f}", flush=True)
