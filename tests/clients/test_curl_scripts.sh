#!/usr/bin/env bash
# clients/curl scripts against a real dupin-server: JSON answer, OBJ answer, error exit, health.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="${DUPIN_SERVER_BIN:-$REPO/build/server/dupin-server}"
[ -x "$BIN" ] || { echo "FAIL: dupin-server binary not found at $BIN (build the dupin-server target first, or set DUPIN_SERVER_BIN)" >&2; exit 1; }
tmp="$(mktemp -d)"
pid=""
cleanup() { [ -n "$pid" ] && kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; rm -rf "$tmp"; return 0; }
trap cleanup EXIT
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')"
DUPIN_HOST=127.0.0.1 DUPIN_PORT="$port" DUPIN_LOG_FORMAT=none "$BIN" >"$tmp/server.log" 2>&1 &
pid=$!
export DUPIN_SERVER="http://127.0.0.1:$port"
for _ in $(seq 1 100); do curl -fs -o /dev/null --max-time 1 "$DUPIN_SERVER/livez" && break; sleep 0.1; done
fails=0; passes=0
check() { if "$@"; then echo "ok   $*"; passes=$((passes + 1)); else echo "FAIL $*"; fails=$((fails + 1)); fi; }

PYTHONPATH="$REPO/tests/clients:$REPO/clients/python" python3 -c "
from dupin_test_server import height_field
from dupin_client import write_obj
v, f = height_field(8, kind='dome'); write_obj(v, '$tmp/in.obj', faces=f)"
C="$REPO/clients/curl"
check bash "$C/health.sh"
check bash -c "bash '$C/remesh-json.sh' '$tmp/in.obj' 'method=tpi' > '$tmp/out.json'"
check python3 -c "
import json; r = json.load(open('$tmp/out.json'))
assert len(r['faces']) == len(r['mesh']['faces']) > 0 and 'statistics' in r, r.keys()"
check bash "$C/remesh-obj.sh" "$tmp/in.obj" "$tmp/out.obj" "method=tpi"
check python3 -c "
import json
faces = [l for l in open('$tmp/out.obj') if l.startswith('f ')]
assert len(faces) == len(json.load(open('$tmp/out.json'))['faces']), len(faces)"
# A bad parameter: exit 22, the error JSON (naming the field) on stderr, no output file.
set +e
bash "$C/remesh-obj.sh" "$tmp/in.obj" "$tmp/bad.obj" "method=tpi&a=-1" 2>"$tmp/err.txt"; rc=$?
set -e
check test "$rc" -eq 22
check grep -q '"field":"params.a"' "$tmp/err.txt"
check test ! -e "$tmp/bad.obj"
# remesh-json.sh on an error: nothing on stdout (the result file stays empty), the error on stderr.
set +e
bash "$C/remesh-json.sh" "$tmp/in.obj" "method=tpi&a=-1" >"$tmp/bad.json" 2>"$tmp/err2.txt"; rc=$?
set -e
check test "$rc" -eq 22
check test ! -s "$tmp/bad.json"
check grep -q '"field":"params.a"' "$tmp/err2.txt"
kill "$pid"; wait "$pid" 2>/dev/null || true; pid=""
check bash -c "! bash '$C/health.sh' >/dev/null 2>&1"

# What is retried: a refused connection (the server starts a moment later) and a 503 (one busy
# worker, no queue), but never a 504 (the server spent its whole deadline: the log shows one request).
start_server() {  # PORT LOG ENV...: dupin-server in the background, its pid in $pid
  local p="$1" log="$2"; shift 2
  env DUPIN_HOST=127.0.0.1 DUPIN_PORT="$p" DUPIN_LOG_FORMAT=text DUPIN_TEST_HOOKS=1 "$@" "$BIN" >"$log" 2>&1 &
  pid=$!
  for _ in $(seq 1 100); do curl -fs -o /dev/null --max-time 1 "http://127.0.0.1:$p/livez" && break; sleep 0.1; done
}
port2="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')"
export DUPIN_SERVER="http://127.0.0.1:$port2"
DUPIN_RETRIES=5 bash "$C/remesh-json.sh" "$tmp/in.obj" "method=tpi" >"$tmp/late.json" 2>"$tmp/late.err" &
late=$!
sleep 1.5
start_server "$port2" "$tmp/server2.log" DUPIN_WORKERS=1 DUPIN_QUEUE=0 DUPIN_TIMEOUT_S=2
check wait "$late"
check grep -q "cannot connect" "$tmp/late.err"
check python3 -c "import json; assert json.load(open('$tmp/late.json'))['faces']"
curl -s -o /dev/null -H 'Content-Type: application/json' --data-binary '{"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}, "params": {"_test_sleep_ms": 1500}}' "$DUPIN_SERVER/v1/remesh" &
busy=$!
sleep 0.3
check bash -c "bash '$C/remesh-json.sh' '$tmp/in.obj' 'method=tpi' >'$tmp/busy.json' 2>'$tmp/busy.err'"
check grep -q "server busy (503)" "$tmp/busy.err"
wait "$busy" || true
set +e
bash "$C/remesh-obj.sh" "$tmp/in.obj" "$tmp/slow.obj" "method=tpi&_test_sleep_ms=5000" 2>"$tmp/slow.err"; rc=$?
set -e
check test "$rc" -eq 22
check grep -q '"code":"timeout"' "$tmp/slow.err"
check test "$(grep -c "status=504\| 504 " "$tmp/server2.log")" -eq 1
echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
