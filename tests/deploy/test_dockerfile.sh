#!/usr/bin/env bash
# Checks docker/Dockerfile without a Docker engine: the build stage installs packages
# only through scripts/install-deps.sh (the script README and CI use), the runtime stage installs
# a package for every shared library that dupin-server links (ldd + dpkg -S), runs as non-root,
# exposes the port, health-checks /livez with a probe that works against a real server, and every
# DUPIN_* variable it sets is documented in README.md; nginx/compose/k8s agree on the limits.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
BIN="${DUPIN_SERVER_BIN:-$REPO/build/server/dupin-server}"
[ -x "$BIN" ] || { echo "FAIL: dupin-server binary not found at $BIN (build the dupin-server target first, or set DUPIN_SERVER_BIN)" >&2; exit 1; }
command -v dpkg >/dev/null || { echo "FAIL: dpkg not found (Debian required)" >&2; exit 1; }

# Every shared library of the binary → the Debian package that ships it.
libs="$(mktemp)"
srv_pid=""
cleanup() {
  rm -f "$libs" "$libs.hc" "$libs.help"
  [ -n "$srv_pid" ] && kill "$srv_pid" 2>/dev/null && wait "$srv_pid" 2>/dev/null
  return 0
}
trap cleanup EXIT
ldd "$BIN" | awk '/=>/ { print $1, $3 }' | while read -r name path; do
  [ -e "$path" ] || { echo "$name - missing"; continue; }
  pkg="$(dpkg -S "$path" 2>/dev/null || dpkg -S "$(readlink -f "$path")" 2>/dev/null || dpkg -S "/usr$path" 2>/dev/null || true)"
  echo "$name ${pkg%%:*}"
done >"$libs"
"$BIN" --help >"$libs.help" 2>&1 || true

python3 - "$REPO" "$libs" <<'PY'
import re, sys
repo, libs_file = sys.argv[1], sys.argv[2]
failures = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)

sys.path.insert(0, repo + "/tests/deploy")
from deploy_files import Dockerfile, expand
dockerfile = Dockerfile(open(repo + "/docker/Dockerfile").read())
stages = dockerfile.stages
check(len(stages) >= 2, "multi-stage Dockerfile (%d stages)" % len(stages))
build = dockerfile.stage("build") or stages[0]
runtime = dockerfile.stage("runtime") or stages[-1]
check(runtime is stages[-1], "the runtime stage is the last one (what docker build tags)")
# By tag here (digest args empty); test_manifests.py checks the digest mechanism.
base = lambda st: expand(st["from"], {k: v for k, v in dockerfile.args.items() if not k.endswith("_DIGEST")})
check(re.fullmatch(r"debian:12\.\d+", base(build)) is not None, "build stage FROM a Debian 12 point release (%s)" % base(build))
check(re.fullmatch(r"debian:12\.\d+(-slim)?", base(runtime)) is not None, "runtime stage FROM a Debian 12 point release[-slim] (%s)" % base(runtime))
brun = " ".join(l for l in build["lines"] if l.upper().startswith("RUN "))
check(re.search(r"scripts/install-deps\.sh\s+build\b", brun) is not None, "build stage runs scripts/install-deps.sh build")
check(any(re.match(r"COPY\s+.*scripts/install-deps\.sh", l) for l in build["lines"]), "build stage copies scripts/install-deps.sh")
check("apt-get install" not in brun, "build stage installs no packages of its own (one package list)")
check(re.search(r"cmake\s+--build\s+\S+\s+--target\s+dupin-server", brun) is not None, "build stage builds the dupin-server target")
# CI and README use the same script: .ci/run -> scripts/test.sh -> scripts/build.sh -> install-deps.sh
ci = open(repo + "/.ci/run").read()
test_sh = open(repo + "/scripts/test.sh").read()
build_sh = open(repo + "/scripts/build.sh").read()
readme = open(repo + "/README.md").read()
check("scripts/test.sh" in ci and "scripts/build.sh" in test_sh and "install-deps.sh" in build_sh,
      "CI installs through scripts/install-deps.sh (.ci/run -> test.sh -> build.sh)")
check("scripts/install-deps.sh" in readme or "scripts/build.sh" in readme or "scripts/test.sh" in readme,
      "README installs through the same scripts")

rrun = " ".join(l for l in runtime["lines"] if l.upper().startswith("RUN "))
m = re.search(r"apt-get install\s+(.*?)(&&|$)", rrun)
pkgs = set(t for t in (m.group(1).split() if m else []) if not t.startswith("-"))
check(bool(pkgs), "runtime stage installs packages: " + " ".join(sorted(pkgs)))
for line in open(libs_file):
    name, pkg = line.split()
    check(pkg in pkgs, "runtime library %s is provided by %s, installed in the runtime stage" % (name, pkg))
check(not re.search(r"\b(build-essential|cmake|ninja-build|g\+\+|gcc|[a-z0-9.+-]+-dev)\b", " ".join(pkgs)),
      "runtime stage installs no compilers or -dev packages")
check(any(re.match(r"COPY\s+--from=\S+\s+\S*dupin-server\s", l) for l in runtime["lines"]), "runtime copies dupin-server from the build stage")
user = [l.split(None, 1)[1] for l in runtime["lines"] if l.upper().startswith("USER ")]
check(bool(user) and user[-1].split(":")[0] not in ("root", "0"), "runs as a non-root USER (%s)" % (user[-1] if user else "none"))
check(any(re.match(r"EXPOSE\s+8080\b", l) for l in runtime["lines"]), "EXPOSE 8080")
hc = [l for l in runtime["lines"] if l.upper().startswith("HEALTHCHECK ")]
check(bool(hc) and "/livez" in hc[0], "HEALTHCHECK probes /livez")
env = " ".join(l[4:] for l in runtime["lines"] if l.upper().startswith("ENV "))
names = re.findall(r"(DUPIN_[A-Z_]+)=", env)
defaults = dict(re.findall(r"(DUPIN_[A-Z_]+)=(\S+)", env))
check(len(names) >= 7, "ENV sets the DUPIN_* configuration (%d variables)" % len(names))
dep = readme.split("## Deployment", 1)[1] if "## Deployment" in readme else ""
dep = dep.split("\n## ", 1)[0]
for n in names:
    check(n in dep and re.search(re.escape(n) + r"[^\n]*`?" + re.escape(defaults[n]) + r"\b", dep) is not None,
          "%s documented with its default %s in README ## Deployment" % (n, defaults[n]))
# Every variable the server reads (its --help lists them) is documented in the README.
for n in sorted(set(re.findall(r"DUPIN_[A-Z_]+", open(libs_file + ".help").read()))):
    check(n in dep, "%s (from dupin-server --help) documented in README ## Deployment" % n)
for n in ("DUPIN_PORT", "DUPIN_WORKERS", "DUPIN_QUEUE", "DUPIN_MAX_BODY_MB", "DUPIN_TIMEOUT_S", "DUPIN_LOG_FORMAT"):
    check(n in names, "Dockerfile sets " + n)
# The service's limits and the load balancer's agree.
nginx = open(repo + "/docker/nginx.conf").read()
body = re.search(r"client_max_body_size\s+(\d+)m;", nginx)
check(body is not None and body.group(1) == defaults.get("DUPIN_MAX_BODY_MB"), "nginx client_max_body_size equals DUPIN_MAX_BODY_MB")
rt = re.search(r"proxy_read_timeout\s+(\d+)s;", nginx)
check(rt is not None and int(rt.group(1)) > float(defaults.get("DUPIN_TIMEOUT_S", "1e9")), "nginx proxy_read_timeout exceeds DUPIN_TIMEOUT_S")
nu = re.search(r"proxy_next_upstream\s+([^;]+);", nginx)
for tok in ("error", "http_502", "http_503", "non_idempotent"):
    check(nu is not None and tok in nu.group(1).split(), "nginx proxy_next_upstream has " + tok)
# A job that timed out used its whole deadline: running it again on the next replica multiplies the cost.
for tok in ("timeout", "http_504"):
    check(nu is not None and tok not in nu.group(1).split(), "nginx proxy_next_upstream never retries " + tok)
compose = open(repo + "/docker/compose.yaml").read()
cb = re.search(r'DUPIN_MAX_BODY_MB:\s*"?(\d+)', compose)
check(cb is not None and cb.group(1) == body.group(1), "compose DUPIN_MAX_BODY_MB equals nginx client_max_body_size")
k8s = open(repo + "/docker/k8s/deployment.yaml").read()
check(re.search(r"readinessProbe:.*?path:\s*/readyz", k8s, re.S) is not None, "k8s readiness probe on /readyz")
check(re.search(r"livenessProbe:.*?path:\s*/livez", k8s, re.S) is not None, "k8s liveness probe on /livez")
check("requests:" in k8s and "limits:" in k8s, "k8s resource requests and limits")
open(libs_file + ".hc", "w").write(re.search(r'CMD\s+\[\s*"bash",\s*"-c",\s*"(.*)"\s*\]', hc[0]).group(1).replace('\\\\', '\\') if hc else "")
if failures:
    sys.exit("%d Dockerfile check(s) failed" % len(failures))
PY

# The HEALTHCHECK command itself, run against a real server and against a closed port.
probe="$(cat "$libs.hc")"; rm -f "$libs.hc" "$libs.help"
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')"
DUPIN_HOST=127.0.0.1 DUPIN_PORT="$port" DUPIN_LOG_FORMAT=none "$BIN" >/dev/null 2>&1 &
srv_pid=$!
for _ in $(seq 1 100); do curl -fs -o /dev/null --max-time 1 "http://127.0.0.1:$port/livez" && break; sleep 0.1; done
DUPIN_PORT="$port" timeout 5 bash -c "$probe" || { echo "FAIL: the HEALTHCHECK command fails against a live server" >&2; exit 1; }
echo "ok   HEALTHCHECK command succeeds against a live server"
kill "$srv_pid"; wait "$srv_pid" 2>/dev/null || true; srv_pid=""
if DUPIN_PORT="$port" timeout 5 bash -c "$probe" 2>/dev/null; then echo "FAIL: the HEALTHCHECK command succeeds with no server" >&2; exit 1; fi
echo "ok   HEALTHCHECK command fails with no server"
echo "1 passed, 0 failed"
