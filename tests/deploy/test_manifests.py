#!/usr/bin/env python3
"""Checks the deployment files without Docker or a cluster: docker/k8s/*.yaml against the fields
and types the API server takes (k8s_schema.py) and the rules the service needs (seccomp, spread,
a disruption budget, CPU and queue-depth autoscaling with the adapter rule behind it); compose and
every documented `docker run` against the sizing rule of docker/k8s/README.md and the drain time;
base images by exact tag with a digest build arg that docker/digests.sh fills in.

DUPIN_SERVER_BIN: the dupin-server whose /metrics the HPA reads. DUPIN_REPO: check another
checkout's files (default: this one)."""
import glob
import hashlib
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from deploy_files import (Checks, Dockerfile, docker_bytes, drain_s, duration_s, expand, gib, k8s_quantity,  # noqa: E402
                          memory_needed, sizing_rule, start_server, variables)
from k8s_schema import check_object  # noqa: E402

REPO = os.environ.get("DUPIN_REPO") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
check = Checks()


def read(rel):
    path = os.path.join(REPO, rel)
    return open(path).read() if os.path.exists(path) else ""


def deployment_section(readme):
    dep = readme.split("## Deployment", 1)[1] if "## Deployment" in readme else ""
    return dep.split("\n## ", 1)[0]


def subset(a, b):
    return bool(a) and all(b.get(k) == v for k, v in a.items())


# --- Kubernetes ------------------------------------------------------------------------------------

def load_k8s():
    """{kind: object} of the manifests in docker/k8s, and the files that are manifests."""
    kinds, files = {}, []
    for path in sorted(glob.glob(os.path.join(REPO, "docker", "k8s", "*.yaml"))):
        rel = os.path.relpath(path, REPO)
        docs = [d for d in yaml.safe_load_all(open(path)) if d is not None]
        if not any(isinstance(d, dict) and "kind" in d for d in docs):
            continue  # e.g. Helm values, not for kubectl apply
        files.append(rel)
        for d in docs:
            errors = check_object(d)
            check(not errors, "%s %s matches the API schema%s" % (rel, d.get("kind"), "".join("\n       " + e for e in errors)))
            kinds[d.get("kind")] = d
    for kind in ("Deployment", "Service", "PodDisruptionBudget", "HorizontalPodAutoscaler"):
        check(kind in kinds, "docker/k8s has a %s" % kind)
    return kinds, files


def container_env(dep, image_env):
    pod = dep["spec"]["template"]["spec"]
    c = pod["containers"][0]
    env = dict(image_env)
    env.update({e["name"]: e["value"] for e in c.get("env") or []})
    return pod, c, env


def check_deployment(dep, rule, image_env):
    pod, c, env = container_env(dep, image_env)
    labels = dep["spec"]["template"]["metadata"].get("labels") or {}
    check(subset(dep["spec"]["selector"]["matchLabels"], labels), "Deployment selector matches its pod labels")
    seccomp = ((pod.get("securityContext") or {}).get("seccompProfile") or {}).get("type")
    per_container = all(((x.get("securityContext") or {}).get("seccompProfile") or {}).get("type") == "RuntimeDefault"
                        for x in pod["containers"])
    check(seccomp == "RuntimeDefault" or per_container, "pods run with seccompProfile RuntimeDefault (got %s)" % seccomp)
    spread = [t for t in pod.get("topologySpreadConstraints") or []
              if subset((t.get("labelSelector") or {}).get("matchLabels") or {}, labels)]
    check(any(t["topologyKey"] == "kubernetes.io/hostname" for t in spread),
          "topologySpreadConstraints spread the pods over nodes (kubernetes.io/hostname, selecting the pods)")
    workers = int(env.get("DUPIN_WORKERS", "0"))
    faces = int(env.get("DUPIN_MAX_FACES", "2000000"))
    res = c["resources"]
    check(workers > 0, "k8s DUPIN_WORKERS > 0 (got %d; 0 counts the node's cores, not the pod's)" % workers)
    check(k8s_quantity(res["limits"]["cpu"]) == workers == k8s_quantity(res["requests"]["cpu"]),
          "k8s requests.cpu = limits.cpu = DUPIN_WORKERS (%s, %s, %d)" % (res["requests"]["cpu"], res["limits"]["cpu"], workers))
    check(int(env.get("DUPIN_CORES", "0")) == k8s_quantity(res["limits"]["cpu"]),
          "k8s DUPIN_CORES = limits.cpu (%s, %s; 0 counts the node's cores)" % (env.get("DUPIN_CORES"), res["limits"]["cpu"]))
    need = memory_needed(rule, workers, faces)
    have = k8s_quantity(res["limits"]["memory"])
    check(have is not None and have >= need, "k8s limits.memory %s >= %d workers x %d B x %d faces + %d MiB = %s"
          % (res["limits"]["memory"], workers, rule[0], faces, rule[1] >> 20, gib(need)))
    grace = pod["terminationGracePeriodSeconds"]
    check(grace > drain_s(env) + 1, "terminationGracePeriodSeconds %s > the %.0f s drain + 1 s" % (grace, drain_s(env)))
    return labels, c


def check_pdb_service_hpa(kinds, labels, container):
    pdb, svc, hpa, dep = (kinds.get(k) for k in ("PodDisruptionBudget", "Service", "HorizontalPodAutoscaler", "Deployment"))
    min_replicas = (hpa or {}).get("spec", {}).get("minReplicas", 1)
    if pdb:
        check(subset(pdb["spec"]["selector"]["matchLabels"], labels), "PodDisruptionBudget selects the Deployment's pods")
        s = pdb["spec"]
        if isinstance(s.get("maxUnavailable"), int):
            check(s["maxUnavailable"] >= 1, "PodDisruptionBudget lets a drain evict a pod (maxUnavailable >= 1)")
        if isinstance(s.get("minAvailable"), int):
            check(s["minAvailable"] < min_replicas,
                  "PodDisruptionBudget minAvailable %d < minReplicas %d (else no drain ever proceeds)" % (s["minAvailable"], min_replicas))
    if svc:
        check(subset(svc["spec"]["selector"], labels), "Service selects the Deployment's pods")
        names = {p.get("name") for p in container.get("ports") or []}
        numbers = {p.get("containerPort") for p in container.get("ports") or []}
        for p in svc["spec"]["ports"]:
            t = p.get("targetPort", p["port"])
            check(t in names or t in numbers, "Service targetPort %s is a container port" % t)
    if not hpa:
        return None
    ref = hpa["spec"]["scaleTargetRef"]
    check(ref == {"apiVersion": "apps/v1", "kind": "Deployment", "name": dep["metadata"]["name"]},
          "HPA scales the Deployment (%s)" % ref)
    check(min_replicas >= 2, "HPA minReplicas >= 2: a drained or evicted pod leaves one serving")
    metrics = hpa["spec"]["metrics"]
    check(any(m["type"] == "Resource" and m.get("resource", {}).get("name") == "cpu" for m in metrics), "HPA scales on CPU")
    pods = [m["pods"]["metric"]["name"] for m in metrics if m["type"] == "Pods" and "pods" in m]
    check("dupin_queue_depth" in pods, "HPA scales on the Pods metric dupin_queue_depth (got %s)" % (pods or "none"))
    return "dupin_queue_depth" if "dupin_queue_depth" in pods else None


def check_metric_pipeline(dep, container, metric):
    """Prometheus scrapes the pods and the adapter serves the HPA's metric."""
    ann = dep["spec"]["template"]["metadata"].get("annotations") or {}
    ports = {str(p["containerPort"]) for p in container.get("ports") or []}
    check(ann.get("prometheus.io/scrape") == "true" and ann.get("prometheus.io/port") in ports
          and ann.get("prometheus.io/path") == "/metrics",
          "pod annotations let Prometheus scrape /metrics on the container port (%s)" % ann)
    metric = metric or "dupin_queue_depth"  # what the HPA should read, when it reads none yet
    values = yaml.safe_load(read("docker/k8s/prometheus-adapter-values.yaml") or "{}") or {}
    rules = ((values.get("rules") or {}).get("custom")) or []
    served = [r for r in rules if metric in r.get("seriesQuery", "")
              and (r.get("name") or {}).get("as", metric) == metric
              and re.fullmatch((r.get("name") or {}).get("matches", metric), metric)]
    check(bool(served), "docker/k8s/prometheus-adapter-values.yaml serves %s as a custom metric" % metric)
    for r in served:
        o = (r.get("resources") or {}).get("overrides") or {}
        check(o.get("pod", {}).get("resource") == "pod" and o.get("namespace", {}).get("resource") == "namespace",
              "the adapter rule maps the series' pod and namespace labels (a Pods metric is per pod)")
    doc = read("docker/k8s/README.md")
    check("prometheus-adapter" in doc and metric in doc,
          "docker/k8s/README.md explains the Prometheus adapter behind the HPA's custom metric")


def check_server_exports_queue_depth():
    """/metrics has the gauge the HPA scales on, and it counts a job that waits for the worker."""
    binary = os.environ.get("DUPIN_SERVER_BIN") or os.path.join(REPO, "build", "server", "dupin-server")
    if not check(os.access(binary, os.X_OK), "dupin-server binary at %s (DUPIN_SERVER_BIN)" % binary):
        return
    env = dict(os.environ, DUPIN_WORKERS="1", DUPIN_QUEUE="4", DUPIN_TEST_HOOKS="1", DUPIN_LOG_FORMAT="none")
    proc, base = start_server(binary, env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        body = json.dumps({"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.1]], "faces": [[0, 1, 2], [1, 3, 2]]},
                           "params": {"method": "tpi", "_test_sleep_ms": 1500}}).encode()
        def post():
            req = urllib.request.Request(base + "/v1/remesh", data=body, headers={"Content-Type": "application/json"})
            try:
                urllib.request.urlopen(req, timeout=30).read()
            except OSError:
                pass
        threads = [threading.Thread(target=post) for _ in range(2)]
        for t in threads:
            t.start()
            time.sleep(0.2)
        text, depth = "", None
        for _ in range(40):
            text = urllib.request.urlopen(base + "/metrics", timeout=5).read().decode()
            m = re.search(r"^dupin_queue_depth (\d+)$", text, re.M)
            depth = int(m.group(1)) if m else None
            if depth == 1:
                break
            time.sleep(0.05)
        check("# TYPE dupin_queue_depth gauge" in text, "/metrics exports dupin_queue_depth as a gauge")
        check(depth == 1, "dupin_queue_depth counts the job waiting behind the busy worker (got %s)" % depth)
        for t in threads:
            t.join()
    finally:
        proc.terminate()
        proc.wait(timeout=10)


# --- compose and docker run -----------------------------------------------------------------------

def check_compose(compose, rule, image_env, nginx_conf):
    svc = compose["services"]["dupin"]
    env = dict(image_env)
    env.update({k: str(v) for k, v in (svc.get("environment") or {}).items()})
    limits = ((svc.get("deploy") or {}).get("resources") or {}).get("limits") or {}
    workers = int(env.get("DUPIN_WORKERS", "0"))
    faces = int(env.get("DUPIN_MAX_FACES", "2000000"))
    check(workers > 0, "compose DUPIN_WORKERS > 0 (got %d; 0 counts the host's cores, not the container's)" % workers)
    cpus = float(limits["cpus"]) if "cpus" in limits else None
    check(cpus == workers, "compose limits.cpus = DUPIN_WORKERS (%s, %d)" % (limits.get("cpus"), workers))
    check(cpus == int(env.get("DUPIN_CORES", "0")),
          "compose limits.cpus = DUPIN_CORES (%s, %s; 0 counts the host's cores)" % (limits.get("cpus"), env.get("DUPIN_CORES")))
    need = memory_needed(rule, workers, faces)
    have = docker_bytes(limits.get("memory", ""))
    check(have is not None and have >= need, "compose limits.memory %s >= %d workers x %d B x %d faces + %d MiB = %s"
          % (limits.get("memory"), workers, rule[0], faces, rule[1] >> 20, gib(need)))
    grace = duration_s(svc.get("stop_grace_period", "10s"))
    check(grace is not None and grace > drain_s(env) + 1,
          "compose stop_grace_period %s > the %.0f s drain + 1 s" % (svc.get("stop_grace_period"), drain_s(env)))
    rt = re.search(r"proxy_read_timeout\s+(\d+)s;", nginx_conf)
    check(rt is not None and int(rt.group(1)) > float(env.get("DUPIN_TIMEOUT_S", "300")),
          "nginx proxy_read_timeout %s > compose DUPIN_TIMEOUT_S %s" % (rt.group(1) if rt else None, env.get("DUPIN_TIMEOUT_S")))
    mounts = [v for s in compose["services"].values() for v in s.get("volumes") or [] if "viewer" in str(v)]
    check(not mounts, "compose serves the viewer from the images, not from a host build (%s)" % (mounts or "no mount"))


def commands(text, program):
    """Every command line of `text` that runs `program` ("docker run"), continuations joined, as
    argument lists (prose that only mentions it is skipped)."""
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        line = lines[i].strip().lstrip("#").strip()
        line = re.sub(r"^\$\s+", "", line)
        while line.endswith("\\") and i + 1 < len(lines):
            i += 1
            line = line[:-1] + " " + lines[i].strip().lstrip("#").strip()
        if line.startswith(program + " "):
            out.append(shlex.split(line, comments=True))
        i += 1
    return out


def flag(argv, *names):
    """The value of the last --name V / --name=V / -n V in argv; None if absent."""
    value = None
    for i, a in enumerate(argv):
        for n in names:
            if a == n and i + 1 < len(argv):
                value = argv[i + 1]
            elif a.startswith(n + "="):
                value = a[len(n) + 1:]
    return value


def check_docker_run_docs(rule, image_env):
    sources = {"README.md ## Deployment": deployment_section(read("README.md")),
               "docker/k8s/README.md": read("docker/k8s/README.md"), "docker/Dockerfile": read("docker/Dockerfile")}
    found = 0
    for where, text in sources.items():
        for argv in commands(text, "docker run"):
            found += 1
            env = dict(image_env)
            for i, a in enumerate(argv):
                if a in ("-e", "--env") and i + 1 < len(argv) and "=" in argv[i + 1]:
                    env.update([argv[i + 1].split("=", 1)])
            line = " ".join(argv)
            stop = flag(argv, "--stop-timeout")
            check(stop is not None and float(stop) > drain_s(env) + 1,
                  "%s: `%s` waits longer than the %.0f s drain (--stop-timeout)" % (where, line, drain_s(env)))
            workers = int(env.get("DUPIN_WORKERS", "0"))
            cpus, mem = flag(argv, "--cpus"), flag(argv, "--memory", "-m")
            need = memory_needed(rule, max(workers, 1), int(env.get("DUPIN_MAX_FACES", "2000000")))
            check(workers > 0 and cpus is not None and float(cpus) == workers,
                  "%s: `%s` sets DUPIN_WORKERS > 0 and --cpus to it" % (where, line))
            check(mem is not None and (docker_bytes(mem) or 0) >= need,
                  "%s: `%s` sets --memory >= %s (sizing rule)" % (where, line, gib(need)))
        for argv in commands(text, "docker stop"):
            t = flag(argv, "-t", "--time", "--timeout")
            check(t is not None and float(t) > drain_s(image_env) + 1, "%s: `%s` waits for the drain" % (where, " ".join(argv)))
    check(found >= 1, "README documents a `docker run` (%d found)" % found)


# --- base images ----------------------------------------------------------------------------------

FAKE = "sha256:" + "0" * 64
EXACT_TAG = re.compile(r"^[a-z0-9][a-z0-9._/-]*:\d+\.\d+(\.\d+)?(-[a-z0-9]+)?$")


def pinned_by_digest_arg(where, expr, defaults):
    """expr = <image>:<exact tag>${D:+@${D}}: by tag until D is set, then by digest. Returns
    (D, the image by tag) or None."""
    m = re.search(r"\$\{([A-Z0-9_]+_DIGEST):\+@\$\{\1\}\}$", expr)
    if not check(m is not None, "%s: %s pins its digest with a ${X_DIGEST:+@${X_DIGEST}} argument" % (where, expr)):
        return None
    d = m.group(1)
    tagged = expand(expr, dict(defaults, **{d: ""}))
    check(EXACT_TAG.match(tagged) is not None, "%s: %s is an exact version tag (not latest, a codename or a major)" % (where, tagged))
    check(expand(expr, dict(defaults, **{d: FAKE})) == tagged + "@" + FAKE, "%s: with %s set the image is %s@sha256:..." % (where, d, tagged))
    check(defaults.get(d, "") == "" or re.fullmatch(r"sha256:[0-9a-f]{64}", defaults[d]) is not None,
          "%s: %s's default is empty or a real digest" % (where, d))
    return d, tagged


def check_base_images(dockerfile, compose, readme):
    pins = {}  # digest variable -> image by tag
    seen = set()  # earlier stage names (FROM build) and images already checked
    for s in dockerfile.stages:
        if s["from"] not in seen:
            p = pinned_by_digest_arg("Dockerfile FROM", s["from"], dockerfile.args)
            if p:
                pins[p[0]] = p[1]
        seen |= {s["name"], s["from"]}
    build_args = {n for n in dockerfile.args if n.endswith("_DIGEST")}
    for name, svc in compose["services"].items():
        if "build" in svc:
            args = (svc["build"] or {}).get("args") or []
            passed = set(args) if isinstance(args, list) else set(args)
            check(build_args <= {a.split("=", 1)[0] for a in passed},
                  "compose %s passes the digest build args %s" % (name, ", ".join(sorted(build_args))))
        elif "image" in svc:
            p = pinned_by_digest_arg("compose %s image" % name, svc["image"], {})
            if p:
                pins[p[0]] = p[1]
    release = dockerfile.args.get("DEBIAN_RELEASE", "")
    if os.path.exists("/etc/debian_version"):
        here = open("/etc/debian_version").read().strip().split(".")[0]
        check(release.split(".")[0] == here, "DEBIAN_RELEASE %s is Debian %s, whose packages the runtime list names" % (release, here))
    lb = [t for t in pins.values() if t.startswith("nginx:")]
    try:
        v = re.search(r"nginx/(\S+)", subprocess.run(["nginx", "-v"], capture_output=True, text=True).stderr).group(1)
        check(lb == ["nginx:" + v], "compose's nginx is %s, the version tests/deploy/scale_out_test.sh runs nginx.conf with" % v)
    except (OSError, AttributeError):
        check(False, "nginx -v (the scale-out test's nginx) answers")
    check_digests_script(pins)
    dep = deployment_section(readme)
    check("docker/digests.sh" in dep and all(d in dep for d in pins),
          "README ## Deployment shows docker/digests.sh and %s" % ", ".join(sorted(pins)))


def check_digests_script(pins):
    """docker/digests.sh, run against a fake `docker`, exports every digest variable for its image."""
    script = os.path.join(REPO, "docker", "digests.sh")
    if not check(os.access(script, os.X_OK), "docker/digests.sh exists and is executable"):
        return
    with tempfile.TemporaryDirectory() as tmp:
        fake = os.path.join(tmp, "docker")
        with open(fake, "w") as f:  # `docker buildx imagetools inspect IMAGE --format ...` -> sha256(IMAGE)
            f.write('#!/bin/sh\n[ "$1 $2 $3" = "buildx imagetools inspect" ] || exit 3\n'
                    'printf "sha256:%s\\n" "$(printf %s "$4" | sha256sum | cut -c1-64)"\n')
        os.chmod(fake, 0o755)
        r = subprocess.run(["bash", script], capture_output=True, text=True,
                           env=dict(os.environ, PATH=tmp + os.pathsep + os.environ.get("PATH", "")))
    exports = dict(re.findall(r"^export ([A-Z0-9_]+)=(\S+)", r.stdout, re.M))
    check(r.returncode == 0, "docker/digests.sh runs (%s)" % r.stderr.strip())
    for d, image in sorted(pins.items()):
        want = "sha256:" + hashlib.sha256(image.encode()).hexdigest()
        check(exports.get(d) == want, "docker/digests.sh exports %s = the digest of %s" % (d, image))


def check_apply_commands(readme, k8s_files):
    for where, text in (("README.md", deployment_section(readme)), ("docker/k8s/README.md", read("docker/k8s/README.md"))):
        for argv in commands(text, "kubectl apply"):
            listed = {argv[i + 1] for i, a in enumerate(argv) if a == "-f" and i + 1 < len(argv)}
            check(set(k8s_files) <= listed, "%s: `%s` applies every manifest (%s)" % (where, " ".join(argv), ", ".join(k8s_files)))


def main():
    dockerfile = Dockerfile(read("docker/Dockerfile"))
    runtime = dockerfile.stage("runtime") or (dockerfile.stages[-1] if dockerfile.stages else {"lines": []})
    image_env = dockerfile.env(runtime)
    rule = sizing_rule(read("docker/k8s/README.md"))
    if not check(rule is not None, "docker/k8s/README.md states the sizing rule (**N kB per triangle per worker** plus M MB per pod)"):
        return check.exit_code("deployment")
    readme = read("README.md")
    kinds, k8s_files = load_k8s()
    if "Deployment" in kinds:
        labels, container = check_deployment(kinds["Deployment"], rule, image_env)
        metric = check_pdb_service_hpa(kinds, labels, container)
        check_metric_pipeline(kinds["Deployment"], container, metric)
    check_server_exports_queue_depth()
    compose = yaml.safe_load(read("docker/compose.yaml"))
    check_compose(compose, rule, image_env, read("docker/nginx.conf"))
    check_docker_run_docs(rule, image_env)
    check_base_images(dockerfile, compose, readme)
    check_apply_commands(readme, k8s_files)
    return check.exit_code("deployment")


if __name__ == "__main__":
    sys.exit(main())
