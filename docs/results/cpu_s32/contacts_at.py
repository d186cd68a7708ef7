"""MJX's own episode (seed, pattern), then at control step T substep by substep on both engines
from MJX's state: the finger joints and the pad-object contacts (dist, normal) of each engine."""
import json, sys
import numpy as np, jax, jax.numpy as jnp, mujoco
from mujoco import mjx
from safetensors import safe_open
from safetensors.numpy import load_file
from jax_env import movers, objects, learner, selfplay, game
from jax_env.backend import Backend
from jax_env.trainer import to_map
P = "docs/results/cpu_s22/policies/vanilla_rl_lowrate_seed0.safetensors"
md = safe_open(P, "np").metadata(); pol = to_map(load_file(P))
pat = movers.PATTERN_ID[sys.argv[1]]; seed = int(sys.argv[2]); T = int(sys.argv[3])
obj = objects.NAMES.index("tomato_soup_can")
be = Backend(json.dumps({"backend": "mjx"})); env = be.env
robot = be._policy(md["learner"], pol); reading = be._reading(md["env"])
act, _ = selfplay.stepwise_eval_fns(env, reading)
pre = jax.jit(lambda g, a: env._pre(g, a, None, True, 0))
be.reset(seed, [obj], [pat], [0.0], [0.2])
carry = learner.init_carry(robot.cfg, game.OBS_ROBOT, 1); done = jnp.ones(1, bool)
key = jax.random.fold_in(jax.random.key(seed), 7)
s = be.state
for t, k in enumerate(jax.random.split(key, be.cfg.max_steps)):
    carry, a = act(robot, carry, s.game, done, k)
    gm, ctrl = pre(s.game, a)
    if t == T: break
    s = env.step(s, a); done = s.game.done
ph = jax.tree.map(lambda x: x[0], s.phys); ctrl = np.asarray(ctrl[0], np.float64)
m = env.object_models[obj]; dm = mujoco.MjData(m)
dm.qpos[:] = np.asarray(ph.qpos); dm.qvel[:] = np.asarray(ph.qvel); dm.ctrl[:] = ctrl
dm.qacc_warmstart[:] = np.asarray(ph.qacc_warmstart)
mm = mjx.put_model(m)
d = mjx.make_data(mm).replace(qpos=ph.qpos, qvel=ph.qvel, ctrl=jnp.asarray(ctrl, jnp.float32), qacc_warmstart=ph.qacc_warmstart)
step = jax.jit(lambda d: mjx.step(mm, d)); fwd = jax.jit(lambda d: mjx.forward(mm, d))
names = [m.geom(i).name for i in range(m.ngeom)]
def mjx_contacts(d):
    c = d._impl.contact; out = []
    for i in range(c.dist.shape[0]):
        if float(c.dist[i]) < 0:
            g1, g2 = int(c.geom[i][0]), int(c.geom[i][1])
            if "pad" in names[g1] + names[g2]:
                out.append((names[g1], names[g2], round(float(c.dist[i]) * 1000, 2), np.round(np.asarray(c.frame[i][0]), 2).tolist()))
    return out
def native_contacts():
    out = []
    for c in dm.contact[:dm.ncon]:
        n1, n2 = names[c.geom1], names[c.geom2]
        if "pad" in n1 + n2:
            out.append((n1, n2, round(float(c.dist) * 1000, 2), np.round(c.frame[:3], 2).tolist()))
    return out
for i in range(env.cfg.substeps):
    mujoco.mj_forward(m, dm); d = fwd(d)
    print(f"substep {i}: fingers native {dm.qpos[7]:.4f},{dm.qpos[8]:.4f} mjx {float(d.qpos[7]):.4f},{float(d.qpos[8]):.4f}")
    print("   native", native_contacts()); print("   mjx   ", mjx_contacts(d), flush=True)
    mujoco.mj_step(m, dm); d = step(d)
