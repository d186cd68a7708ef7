"""Why GraspARL seed 2 fails the drill: per episode (arc, speed ratio 0.2-0.3, native physics), the
steps with the gripper centre in the OBB, closed, and colliding. usage: [DIAG_ENV=JSON] python drill_diag.py POLICY...
(from the repo root: .venv/bin/python docs/results/cpu_s12/drill/drill_diag.py FILE...)"""
import json, os, sys
import numpy as np, jax, jax.numpy as jnp
from safetensors import safe_open
from jax_env.backend import Backend
from jax_env import learner, game

def load(path):
    with safe_open(path, "np") as f:
        meta = f.metadata(); tensors = {k: f.get_tensor(k) for k in f.keys()}
    m = [(k, {"float32": "F32", "int32": "I32"}[a.dtype.name], list(a.shape), a.tobytes()) for k, a in tensors.items()]
    return m, meta["learner"], meta.get("env", "{}")

# DIAG_ENV='{"r_box_region": "parts"}' runs it with those [env] keys (in_box is then that test)
b = Backend(json.dumps({"backend": "native", "env": json.loads(os.environ.get("DIAG_ENV", "{}"))}))
info = json.loads(b.info())
obj = info["objects"].index("power_drill"); pat = info["patterns"].index("arc")
for path in sys.argv[1:]:
    m, lj, ej = load(path)
    robot = b._policy(lj, m); reading = b._reading(ej)

    @jax.jit  # once per policy: the episodes below reuse the compiled step
    def act(c, gm, d, k):
        c, out = learner.act(robot, c, gm.obs_robot, d, k, deterministic=True)
        return c, b.env.robot_action(gm, out["action"], reading), out["action"]

    for seed in range(3):
        b.reset(seed, [obj], [pat], [0.2], [0.3])
        carry = learner.init_carry(robot.cfg, game.OBS_ROBOT, 1); done = jnp.ones(1, bool)
        inbox = closed = coll = 0; d12 = []; g_act = []
        for t, k in enumerate(jax.random.split(jax.random.key(seed), 300)):
            carry, a, raw = act(carry, b.state.game, done, k)
            b.state = b.env.step(b.state, a); gm = b.state.game; done = gm.done  # the LSTM resets only at episode starts
            if bool(gm.done[0]): break
            inbox += int(gm.in_box[0]); closed += int(gm.closed_for[0] > 0); coll += int(gm.collided[0]); d12.append(float(gm.d12[0])); g_act.append(float(raw[0, 4]))
        print(path.split('/')[-2] if 'candidates' in path else path.split('/')[-1], "seed", seed, "steps", t + 1, "success", bool(gm.success[0]),
              "in_box", inbox, "closed", closed, "collided", coll, "d12 min/last %.3f/%.3f" % (min(d12), d12[-1]), "g mean %.2f" % np.mean(g_act))
