#!/usr/bin/env bash
# Two builds' planarization side by side from one run: `dupin-bench --real --planarize` of each,
# mesh by mesh and alternating (so both see the same machine load), the guided-projection rows
# of both and the soft solver's row once, labelled by build.
# usage: bench/planarize_revisions.sh OLD_BUILD_DIR NEW_BUILD_DIR [OLD_LABEL NEW_LABEL]
#   e.g. git worktree add /tmp/old <rev> && cmake -S /tmp/old -B /tmp/old/build -G Ninja \
#        -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build --target dupin-bench
# env: DUPIN_MESHES (default ../shared/data/meshes: the real meshes; skipped when absent),
#      DUPIN_BENCH_REPEATS (default 1: each row the fastest of this many runs; both builds need --repeats)
set -euo pipefail
old=${1:?old build dir}; new=${2:?new build dir}
old_label=${3:-old}; new_label=${4:-new}
meshes=${DUPIN_MESHES:-$(dirname "$0")/../../shared/data/meshes}
if [ ! -d "$meshes" ]; then echo "planarize_revisions: no meshes at $meshes; nothing to compare" >&2; exit 0; fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
repeats=()
if [ "${DUPIN_BENCH_REPEATS:-1}" -gt 1 ]; then repeats=(--repeats "$DUPIN_BENCH_REPEATS"); fi
# The header is the new build's (both builds must print the same columns).
"$new/bench/dupin-bench" --real --planarize --meshes "$tmp/none" | grep -m1 '^| mesh | solver |' || true
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for m in "$meshes"/*.off "$meshes"/*.obj; do
  [ -e "$m" ] || continue
  rm -rf "$tmp/one"; mkdir "$tmp/one"; ln -s "$(realpath "$m")" "$tmp/one/"
  "$new/bench/dupin-bench" --real --planarize "${repeats[@]}" --meshes "$tmp/one" > "$tmp/new.md"
  "$old/bench/dupin-bench" --real --planarize "${repeats[@]}" --meshes "$tmp/one" > "$tmp/old.md"
  # Rows of this mesh (and of its Loop-subdivided versions), old build then new build.
  for row in $(grep -o '^| [^|]* |' "$tmp/new.md" | grep -v ' mesh \|---' | sort -u | tr ' ' '~'); do
    name=$(echo "$row" | tr '~' ' ')
    grep -F "$name local/global" "$tmp/new.md" || true
    grep -F "$name guided projection" "$tmp/old.md" | sed "s/guided projection (new)/guided projection ($old_label)/" || true
    grep -F "$name guided projection" "$tmp/new.md" | sed "s/guided projection (new)/guided projection ($new_label)/" || true
  done
done
