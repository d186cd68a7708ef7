# MJX env step on this CPU, batch 64, 20 steps: commit 175f9e7 (capsule can, a worktree at
# /tmp/s32/head: git worktree add /tmp/s32/head 175f9e7) against this tree, alternated twice
for i in 1 2; do
  for t in /tmp/s32/head /work/main; do
    (cd $t && PYTHONPATH=$t /work/main/.venv/bin/python -c "
from jax_env.commands import bench_env; import json
r = json.loads(bench_env('mjx', 64, 20)); print('$t', round(r['control_steps_per_s']), 'ctrl/s, compile', round(r['compile_s']), 's')" 2>&1 | grep -v warp)
  done
done
