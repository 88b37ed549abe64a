#!/usr/bin/env bash
# Byte-identity of two builds' outputs: `dupin remesh` (defaults) of every mesh in the shared
# folder with each build's CLI; one table row per mesh (OBJ identical or not, exit codes, seconds).
# usage: bench/compare_outputs.sh OLD_BUILD_DIR NEW_BUILD_DIR
# env: DUPIN_MESHES (default ../shared/data/meshes; skipped with a message when absent)
set -uo pipefail
old=${1:?old build dir}; new=${2:?new build dir}
meshes=${DUPIN_MESHES:-$(dirname "$0")/../../shared/data/meshes}
if [ ! -d "$meshes" ]; then echo "compare_outputs: no meshes at $meshes; nothing to compare" >&2; exit 0; fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| mesh | OBJ old vs new | exit old / new | s old / new |"
echo "|---|---|---|---|"
differ=0
for m in "$meshes"/*.off "$meshes"/*.obj; do
  [ -e "$m" ] || continue
  b=$(basename "$m"); b=${b%.*}
  for which in old new; do
    dir=$old; [ $which = new ] && dir=$new
    t0=$EPOCHREALTIME
    "$dir/cli/dupin" remesh "$m" -o "$tmp/$which.obj" >/dev/null 2>&1; echo $? >"$tmp/$which.rc"
    awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }' >"$tmp/$which.s"
  done
  if cmp -s "$tmp/old.obj" "$tmp/new.obj"; then r=identical; else r=DIFFERENT; differ=1; fi
  printf '| %s | %s | %s / %s | %.2f / %.2f |\n' "$b" "$r" "$(cat "$tmp/old.rc")" "$(cat "$tmp/new.rc")" \
    "$(cat "$tmp/old.s")" "$(cat "$tmp/new.s")"
  rm -f "$tmp"/*.obj
done
exit $differ
