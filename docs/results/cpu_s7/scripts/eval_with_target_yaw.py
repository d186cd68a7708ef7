"""Test-pattern SR of a robot policy read with a given env.target_yaw, for a policy trained with a
non-default one (`grasparl eval` refuses those until a policy's action settings travel with it).
The same 288-episode protocol as the session's `grasparl eval` rows (the four test patterns x
intervals ending at 0.1, 0.3, 0.5 x six objects x 4 episodes), other episode seeds.

    .venv/bin/python docs/results/cpu_s7/scripts/eval_with_target_yaw.py POLICY.safetensors TARGET_YAW
"""
import sys, json, numpy as np, jax
from safetensors.numpy import load_file
from safetensors import safe_open
from jax_env import game, selfplay, objects
from jax_env.env import Env
from jax_env.config import EnvConfig, TEST_PATTERNS
from jax_env.trainer import policy_template, unflatten, POLICY_PREFIXES
path, tyaw = sys.argv[1], float(sys.argv[2])
meta = safe_open(path, 'np').metadata()
robot = unflatten(policy_template(meta['learner'], game.OBS_ROBOT, 5), load_file(path), POLICY_PREFIXES)
env = Env(EnvConfig(target_yaw=tyaw), backend='native', patterns=TEST_PATTERNS)
per_obj = {n: [] for n in objects.NAMES}; allr = []
for pi, p in enumerate(TEST_PATTERNS):
    for ii, (lo, hi) in enumerate([(0.0, 0.1), (0.2, 0.3), (0.4, 0.5)]):
        obj = np.repeat(np.arange(6), 4)
        cells = env.cells(24, obj=obj, pattern=p, ratio=(lo, hi))
        seed = 1000 + 10 * pi + ii
        s = env.reset(jax.random.key(seed), cells=cells)
        r = selfplay.evaluate(env, robot, s, jax.random.key(seed + 7), 300)
        succ = np.asarray(r['success'])
        for k in range(24): per_obj[objects.NAMES[obj[k]]].append(bool(succ[k]))
        allr.extend(succ.tolist())
print(json.dumps({'policy': path, 'target_yaw': tyaw, 'sr': float(np.mean(allr)), 'n': len(allr),
                  'objects': {k: round(float(np.mean(v)), 3) for k, v in per_obj.items()}}))
