"""How fast an object slides on the plate with nothing touching it: the noise floor under
env.pad_slide_max (collision_rule = "gentle_pads"). 64 native environments of the four test
patterns, the robot holding still with its jaw open, 150 control steps, at speed ratios in
(0, 0.5] and (0.9, 1.0]. Run from the repository root:
    .venv/bin/python docs/results/cpu_s16/slide_noise.py"""

import jax
import jax.numpy as jnp
import numpy as np

from jax_env import game
from jax_env.config import EnvConfig
from jax_env.env import Env

env = Env(EnvConfig(), backend="native", patterns=("random_action", "oval", "arc", "random_waypoint"))
slide_j = jax.jit(jax.vmap(lambda q, v: game.slide_speed(env.layout, q, v)))
for ratio in [(0.0, 0.5), (0.9, 1.0)]:
    s = env.reset(jax.random.PRNGKey(0), cells=env.cells(64, ratio=ratio))
    slide, touch = [], []
    for _ in range(150):
        s = env.step(s, jnp.zeros((64, 5)).at[:, 4].set(-1.0))
        slide.append(np.asarray(slide_j(s.game.qpos, s.game.qvel)))
        touch.append(np.asarray(s.game.contact_any.any(-1)))
    slide, touch = np.array(slide), np.array(touch)
    free = slide[~touch]
    print(f"speed ratio {ratio}: slide without contact, m/s: median {np.median(free):.4f}, "
          f"90 % {np.percentile(free, 90):.4f}, 99 % {np.percentile(free, 99):.4f}, max {free.max():.3f}; "
          f"steps with a contact {touch.mean():.3f}")
