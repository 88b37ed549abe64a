#!/usr/bin/env bash
# Smoke test of a freshly started dupin-server: health, info, a remesh of a generated
# OBJ (JSON and OBJ answers, gzip), one Hops call, one error of each kind, SIGTERM.
# usage: tests/smoke/smoke-test.sh [path/to/dupin-server] [path/to/dupin]   (ctest runs it)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
server="${1:-$here/build/server/dupin-server}"
cli="${2:-$here/build/cli/dupin}"
work="$(mktemp -d)"
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() { echo "smoke-test: FAIL: $*" >&2; echo "--- server log" >&2; cat "$work/server.log" >&2 || true; exit 1; }

# A free loopback port (the kernel picks it).
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
base="http://127.0.0.1:$port"

"$server" --bind 127.0.0.1 --port "$port" --workers 2 --queue 4 --max-body-mb 8 --log-format json \
  >"$work/server.log" 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  curl -fsS "$base/livez" >/dev/null 2>&1 && break
  kill -0 "$pid" 2>/dev/null || fail "server exited at start"
  sleep 0.1
done

# expect STATUS CURL-ARGS... : runs curl, checks the status, leaves the body in $work/body
expect() {
  local want="$1"; shift
  local got
  got="$(curl -sS -o "$work/body" -w '%{http_code}' "$@")" || fail "curl $* failed"
  [ "$got" = "$want" ] || fail "expected $want, got $got for: curl $* -> $(head -c 300 "$work/body")"
  echo "ok $want  curl $*" | cut -c1-150
}

expect 200 "$base/livez"
expect 200 "$base/readyz"
expect 200 "$base/v1/info"
grep -q '"hex_size"' "$work/body" || fail "/v1/info lists no hex_size"
expect 200 "$base/metrics"
grep -q '^dupin_http_requests_total' "$work/body" || fail "/metrics has no request counter"

# A generated mesh, or a small embedded octahedron when the CLI is not built.
if [ -x "$cli" ] && "$cli" generate sphere --resolution 16 -o "$work/sphere.obj" >/dev/null 2>&1; then
  mesh="$work/sphere.obj"
else
  mesh="$work/octahedron.obj"
  printf 'v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\nf 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n' >"$mesh"
fi

# Raw OBJ in, JSON out.
expect 200 -X POST -H 'Content-Type: model/obj' --data-binary @"$mesh" "$base/v1/remesh?method=tpi"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["mesh"]["faces"] and j["statistics"], j' "$work/body" \
  || fail "remesh answer has no mesh"
# JSON round trip: the answer's mesh sent back as a JSON request.
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); json.dump({"mesh": {"vertices": j["mesh"]["vertices"], "faces": j["mesh"]["faces"]}, "params": {"method": "tpi"}}, open(sys.argv[2], "w"))' \
  "$work/body" "$work/request.json"
expect 200 -X POST -H 'Content-Type: application/json' --data-binary @"$work/request.json" "$base/v1/remesh"
# OBJ out, gzip both ways.
gzip -c "$mesh" >"$work/mesh.obj.gz"
expect 200 -X POST -H 'Content-Type: model/obj' -H 'Content-Encoding: gzip' -H 'Accept: model/obj' --compressed \
  --data-binary @"$work/mesh.obj.gz" "$base/v1/remesh?method=tpi"
grep -q '^f ' "$work/body" || fail "Accept: model/obj did not return an OBJ"
# The web viewer: served under /viewer/ when built (scripts/build.sh), else a JSON 404.
code="$(curl -sS -o "$work/body" -w '%{http_code}' "$base/viewer/")"
case "$code" in
  200) grep -qi '<html' "$work/body" || fail "/viewer/ is not a page" ; echo "ok 200  viewer" ;;
  404) grep -q '"error"' "$work/body" || fail "/viewer/ 404 is not a JSON error" ; echo "ok 404  viewer not built" ;;
  *) fail "/viewer/ answered $code" ;;
esac
# Hops metadata.
expect 200 "$base/remesh"
grep -q '"Inputs"' "$work/body" || fail "Hops metadata has no Inputs"

# Errors: malformed JSON, unknown param, media type, too large, unknown path.
expect 400 -X POST -H 'Content-Type: application/json' --data '{"mesh": [' "$base/v1/remesh"
grep -q '"field":"body"' "$work/body" || fail "400 does not name the field"
expect 400 -X POST -H 'Content-Type: model/obj' --data-binary @"$mesh" "$base/v1/remesh?no_such_param=1"
expect 415 -X POST -H 'Content-Type: text/html' --data '<p>' "$base/v1/remesh"
head -c $((9 * 1024 * 1024)) /dev/zero >"$work/big.bin"
expect 413 -X POST -H 'Content-Type: model/obj' --data-binary @"$work/big.bin" "$base/v1/remesh"
expect 404 "$base/v9/nothing"
expect 200 "$base/livez"  # still serving

# Graceful stop.
kill -TERM "$pid"
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "server did not stop on SIGTERM"
wait "$pid" || fail "server exited with status $?"
pid=""
grep -q '"status":200' "$work/server.log" || fail "no JSON access log lines"
echo "smoke-test: all passed"
