#!/usr/bin/env bash
# Scale-out test, natively since there is no Docker engine: what docker/compose.yaml runs,
# two dupin-server replicas on loopback ports behind Debian's nginx with docker/nginx.conf
# (templated for the ports), a bounded stream of requests, one replica killed (SIGKILL) while it
# holds requests. Every request must get a correct 200 answer (nginx retries on the survivor) and
# both replicas must have served traffic before the kill. Loopback only; everything is cleaned up.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="${DUPIN_SERVER_BIN:-$REPO/build/server/dupin-server}"
NGINX="${NGINX:-$(command -v nginx || echo /usr/sbin/nginx)}"
REQUESTS="${SCALE_OUT_REQUESTS:-40}"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$BIN" ] || fail "dupin-server binary not found at $BIN (build the dupin-server target first, or set DUPIN_SERVER_BIN)"
[ -x "$NGINX" ] || fail "nginx not found (scripts/install-deps.sh installs nginx-light)"

tmp="$(mktemp -d /tmp/dupin-scale-out.XXXXXX)"
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done 2>/dev/null
  if [ $rc -ne 0 ]; then
    for f in a.log b.log error.log access.log; do
      [ -f "$tmp/$f" ] && { echo "--- $f (tail)"; tail -n 15 "$tmp/$f"; }
    done
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

read -r PA PB PL < <(python3 -c '
import socket
ss = [socket.socket() for _ in range(3)]
for s in ss: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in ss])
for s in ss: s.close()')

# The viewer each replica ships in its image (here: a marker page and script in a temp folder).
mkdir -p "$tmp/viewer"
echo "<!doctype html><title>dupin viewer $$</title>" >"$tmp/viewer/index.html"
echo "export const marker = $$;" >"$tmp/viewer/app.js"

start_replica() {  # name port
  DUPIN_HOST=127.0.0.1 DUPIN_PORT="$2" DUPIN_WORKERS=2 DUPIN_QUEUE=8 DUPIN_LOG_FORMAT=text \
    DUPIN_TEST_HOOKS=1 DUPIN_VIEWER_DIR="$tmp/viewer" "$BIN" >"$tmp/$1.log" 2>&1 &
  pids+=($!)
  echo $! >"$tmp/$1.pid"
}
start_replica a "$PA"
start_replica b "$PB"

# docker/nginx.conf with the marked lines rewritten: upstreams, listen port, pid and temp paths.
sed -e "s|^\( *\)server dupin:8080 \(.*\);.*# @UPSTREAMS@|\1server 127.0.0.1:$PA \2;\n\1server 127.0.0.1:$PB \2;|" \
    -e "s|^\( *\)listen .*# @LISTEN@|\1listen 127.0.0.1:$PL;|" \
    -e "s|^pid .*# @PID@|pid $tmp/nginx.pid;|" \
    -e "s|^error_log .*# @ERROR_LOG@|error_log $tmp/error.log warn;|" \
    -e "s|^\( *\)access_log \([^ ]*\) \(.*\);.*# @ACCESS_LOG@|\1access_log $tmp/access.log \3;|" \
    -e "s|^\( *\)client_body_temp_path .*# @BODY_TEMP@|\1client_body_temp_path $tmp/body;|" \
    -e "s|^\( *\)proxy_temp_path .*# @PROXY_TEMP@|\1proxy_temp_path $tmp/proxy;|" \
    "$REPO/docker/nginx.conf" >"$tmp/nginx.conf"
for marker in "127.0.0.1:$PA" "127.0.0.1:$PB" "listen 127.0.0.1:$PL" "pid $tmp/nginx.pid" "$tmp/access.log" "$tmp/body" "$tmp/proxy"; do
  grep -qF "$marker" "$tmp/nginx.conf" || fail "templating docker/nginx.conf: '$marker' missing (were the @MARKERS@ changed?)"
done
grep -q "server dupin:8080" "$tmp/nginx.conf" && fail "templating docker/nginx.conf left the compose upstream in place"
"$NGINX" -t -q -p "$tmp" -c "$tmp/nginx.conf" -e "$tmp/error.log" || fail "nginx rejects the templated docker/nginx.conf"
"$NGINX" -p "$tmp" -c "$tmp/nginx.conf" -e "$tmp/error.log" -g "daemon off;" &
pids+=($!)

wait_up() {  # url
  for _ in $(seq 1 150); do
    curl -fsS -o /dev/null --max-time 1 "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "$1 did not come up within 15 s"
}
wait_up "http://127.0.0.1:$PA/livez"
wait_up "http://127.0.0.1:$PB/livez"
wait_up "http://127.0.0.1:$PL/livez"

# nginx passes /viewer/ to the replicas: the page and its script as they serve them.
for _ in 1 2; do  # once per replica (round robin)
  page="$(curl -fsS --max-time 5 "http://127.0.0.1:$PL/viewer/")" || fail "GET /viewer/ through nginx failed"
  [ "$page" = "$(cat "$tmp/viewer/index.html")" ] || fail "GET /viewer/ through nginx is not the replicas' viewer: $page"
  type="$(curl -fsS --max-time 5 -o /dev/null -w '%{content_type}' "http://127.0.0.1:$PL/viewer/app.js")" ||
    fail "GET /viewer/app.js through nginx failed"
  case "$type" in text/javascript*) ;; *) fail "the viewer's script comes through nginx as '$type', not JavaScript" ;; esac
done
echo "scale-out: /viewer/ through nginx is the replicas' viewer"

# The stream: REQUESTS remesh requests (method=tpi, each held 300 ms on its replica so both
# replicas always have work in flight), 4 at a time; once B has served some and is busy, kill it.
python3 - "$PL" "$PA" "$PB" "$(cat "$tmp/b.pid")" "$REQUESTS" <<'PY'
import json, math, os, re, signal, sys, threading, time, urllib.error, urllib.request
lb, pa, pb, bpid, total = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])

def mesh(n=8, size=10.0):
    v = [[size * (i / n - .5), size * (j / n - .5), 0.0] for j in range(n + 1) for i in range(n + 1)]
    for p in v:
        p[2] = math.sqrt(max(0.0, (1.2 * size) ** 2 - p[0] ** 2 - p[1] ** 2)) - 1.2 * size
    f = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            f += [[a, a + 1, a + n + 2], [a, a + n + 2, a + n + 1]]
    return v, f

v, f = mesh()
def post(port, params):
    body = json.dumps({"mesh": {"vertices": v, "faces": f}, "params": params}).encode()
    req = urllib.request.Request("http://127.0.0.1:%s/v1/remesh" % port, data=body, method="POST",
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode(errors="replace")[:300]

def served(port):
    with urllib.request.urlopen("http://127.0.0.1:%s/metrics" % port, timeout=5) as r:
        m = re.search(r'dupin_http_requests_total\{route="/v1/remesh",method="POST",status="200"\} (\d+)', r.read().decode())
    return int(m.group(1)) if m else 0

def busy(port):
    try:
        with urllib.request.urlopen("http://127.0.0.1:%s/readyz" % port, timeout=5) as r:
            return json.loads(r.read()).get("workers_busy", 0)
    except urllib.error.HTTPError as e:
        return json.loads(e.read() or b"{}").get("workers_busy", 0)

# A job that runs out of time answers 504 once: nginx must not run it again on the other replica.
status, body = post(lb, {"method": "tpi", "timeout_s": 0.5, "_test_sleep_ms": 1500})
assert status == 504, "expected the replica's 504, got %s %s" % (status, body)

status, ref = post(pa, {"method": "tpi"})  # the correct answer, straight from replica A
assert status == 200, "reference request failed: %s %s" % (status, ref)
ref_faces = ref["mesh"]["faces"]
results, lock, next_i = [None] * total, threading.Lock(), [0]
killed = threading.Event()

def worker():
    while True:
        with lock:
            i = next_i[0]
            next_i[0] += 1
        if i >= total:
            return
        results[i] = post(lb, {"method": "tpi", "_test_sleep_ms": 300})

threads = [threading.Thread(target=worker) for _ in range(4)]
for t in threads:
    t.start()
served_before = None
deadline = time.time() + 60
while time.time() < deadline and not killed.is_set():
    a_n, b_n = served(pa) - 1, served(pb)  # A's count includes the reference request
    if a_n >= 2 and b_n >= 2 and busy(pb) >= 1:
        served_before = (a_n, b_n)
        os.kill(bpid, signal.SIGKILL)
        killed.set()
    else:
        time.sleep(0.05)
for t in threads:
    t.join()

failures = 0
assert killed.is_set(), "replica B was never seen serving and busy: no kill happened"
for i, (status, body) in enumerate(results):
    if status != 200:
        print("request %d: HTTP %s %s" % (i, status, body)); failures += 1
    elif body["mesh"]["faces"] != ref_faces or len(body["faces"]) != len(ref_faces):
        print("request %d: answer differs from the reference" % i); failures += 1
print("scale-out: before the kill A served %d, B served %d; after: A served %d in all"
      % (served_before[0], served_before[1], served(pa) - 1))
if failures:
    sys.exit("%d of %d requests failed" % (failures, total))
PY

timeouts=$(cat "$tmp/a.log" "$tmp/b.log" | grep -c ' 504 ' || true)
[ "$timeouts" -eq 1 ] || fail "the timed-out job ran $timeouts times on the replicas (nginx retried a 504)"
retried=$(grep -c 'upstream=\[[^]]*, ' "$tmp/access.log" || true)
lb_ok=$(grep -c '"POST /v1/remesh[^"]*" 200 ' "$tmp/access.log" || true)
echo "scale-out: nginx answered $lb_ok/$REQUESTS remesh requests with 200, $retried retried on the other replica"
[ "$lb_ok" -eq "$REQUESTS" ] || fail "nginx access log shows $lb_ok of $REQUESTS requests answered 200"
[ "$retried" -ge 1 ] || fail "no request was retried: the kill did not hit an in-flight request (non_idempotent untested)"
echo "1 passed, 0 failed"
