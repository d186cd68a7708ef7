#!/bin/bash
# The device tool sends the working tree (tracked and untracked-not-ignored files plus carried
# paths) and refuses one over 64 MiB; the results' policy files and figures make this repo's
# tracked tree about 137 MB, and the GPU runs need only their configs, their scripts and `.whl`.
#   bash docs/results/device_tree.sh slim KEEP...   delete from the working tree every folder of
#        docs/results except the KEEP ones, and every policies/ folder (top level and in KEEP), so
#        that a device call carries about 5 MB besides `.whl`; refuses if any of it is not committed
#   bash docs/results/device_tree.sh restore        bring every tracked file missing from the working
#        tree back from git (a deliberate deletion not yet committed too)
# The deleted files are tracked, so nothing is lost if a session ends between the two.
set -eu
cd "$(git rev-parse --show-toplevel)"
case "${1:-}" in
  slim)
    shift
    keep=" $* "
    drop=(policies)
    for d in docs/results/*/; do
      n=$(basename "$d")
      if [[ "$keep" == *" $n "* ]]; then
        [ -d "$d/policies" ] && drop+=("${d}policies")
      else
        drop+=("${d%/}")
      fi
    done
    # a kept config whose `extends` chain reaches a dropped folder fails at once on the device
    # (session 50 lost a call's side-by-side timing to that)
    missing=""
    for f in $(for k in $keep; do ls docs/results/"$k"/*.toml 2>/dev/null; done); do
      while n=$(sed -n 's/^extends *= *"\([^"]*\)".*/\1/p' "$f" | head -n 1); [ -n "$n" ]; do
        f=$(realpath -m --relative-to=. "$(dirname "$f")/$n")
        for d in "${drop[@]}"; do [[ "$f" == "${d%/}/"* ]] && missing+="  $f"$'\n'; done
      done
    done
    if [ -n "$missing" ]; then
      echo "device_tree.sh: the kept configs extend files in dropped folders; keep those too:" >&2
      printf '%s' "$missing" | sort -u >&2; exit 1
    fi
    dirty=$(git status --porcelain --untracked-files=all -- "${drop[@]}")
    if [ -n "$dirty" ]; then
      echo "device_tree.sh: not committed, so not deleted:" >&2; echo "$dirty" >&2; exit 1
    fi
    rm -rf "${drop[@]}"
    echo "deleted ${#drop[@]} folders; the tracked tree that travels is now $(git ls-files -z | xargs -0 du -cb 2>/dev/null | tail -n 1 | cut -f1) bytes"
    ;;
  restore)
    git ls-files --deleted -z | xargs -0 -r git checkout --
    git ls-files --deleted | grep -q . && { echo "device_tree.sh: some files did not come back" >&2; exit 1; }
    echo "restored"
    ;;
  *) echo "usage: $0 slim KEEP... | restore" >&2; exit 2 ;;
esac
