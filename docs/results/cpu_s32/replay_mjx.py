"""The reverse of replay.py: MJX's own episode (vanilla RL seed 0 on the tomato soup can), and from
each of its states one control step of native MuJoCo with the same ctrl. Also the contacts of
both engines at the closing steps. usage: replay_mjx.py pattern seeds..."""
import json, sys
import numpy as np, jax, jax.numpy as jnp, mujoco
from safetensors import safe_open
from safetensors.numpy import load_file
from jax_env import movers, objects, learner, selfplay, game
from jax_env.backend import Backend
from jax_env.trainer import to_map
from jax_env.scene import Layout
P = "docs/results/cpu_s22/policies/vanilla_rl_lowrate_seed0.safetensors"
md = safe_open(P, "np").metadata(); pol = to_map(load_file(P))
pat = movers.PATTERN_ID[sys.argv[1]]
obj = objects.NAMES.index("tomato_soup_can")
be = Backend(json.dumps({"backend": "mjx"})); env = be.env
robot = be._policy(md["learner"], pol); reading = be._reading(md["env"])
act, _ = selfplay.stepwise_eval_fns(env, reading)
pre = jax.jit(lambda g, a: env._pre(g, a, None, True, 0))
m = env.object_models[obj]; dm = mujoco.MjData(m); sub = env.cfg.substeps
oq, op = Layout.obj_quat, Layout.obj_pos
def tilt(q): return np.degrees(2 * np.arcsin(np.clip(np.hypot(q[1], q[2]), 0, 1)))
for seed in map(int, sys.argv[2:]):
    be.reset(seed, [obj], [pat], [0.0], [0.2])
    carry = learner.init_carry(robot.cfg, game.OBS_ROBOT, 1); done = jnp.ones(1, bool)
    key = jax.random.fold_in(jax.random.key(seed), 7)
    s = be.state; recs = []
    for k in jax.random.split(key, be.cfg.max_steps):
        carry, a = act(robot, carry, s.game, done, k)
        gm, ctrl = pre(s.game, a)
        ph = jax.tree.map(lambda x: np.asarray(x[0]), s.phys)
        recs.append((ph, np.asarray(ctrl[0], np.float64), int(gm.closed_for[0])))
        s = env.step(s, a); done = s.game.done
        if bool(done[0]): break
    ok = bool(s.game.success[0])
    print(f"seed {seed}: MJX success {ok}, {len(recs)} steps", flush=True)
    if ok: continue
    tilts = [tilt(r[0].qpos[oq]) for r in recs]
    first = next((t for t, x in enumerate(tilts) if x > 10), len(recs) - 1)
    print("  MJX tilt first > 10 deg at step", first, flush=True)
    for t in range(max(0, first - 10), min(len(recs) - 1, first + 2)):
        ph, ctrl, cf = recs[t]
        dm.qpos[:] = ph.qpos; dm.qvel[:] = ph.qvel; dm.act[:] = ph.act if ph.act.size else dm.act
        dm.qacc_warmstart[:] = ph.qacc_warmstart; dm.ctrl[:] = ctrl; dm.time = 0
        mujoco.mj_forward(m, dm)
        cons = [(m.geom(c.geom1).name, m.geom(c.geom2).name, round(float(c.dist) * 1000, 2)) for c in dm.contact[:dm.ncon]]
        for _ in range(sub): mujoco.mj_step(m, dm)
        nx = recs[t + 1][0].qpos
        d = 1000 * np.linalg.norm(dm.qpos[op] - nx[op])
        print(f"  t {t:3d} closed_for {cf:2d} | mjx next: tilt {tilt(nx[oq]):5.1f} z {nx[op][2]:.4f} fingers {nx[7]:.4f},{nx[8]:.4f} "
              f"| native from the same state: tilt {tilt(dm.qpos[oq]):5.1f} d obj {d:5.2f} mm fingers {dm.qpos[7]:.4f},{dm.qpos[8]:.4f} "
              f"| native contacts now {cons}", flush=True)
