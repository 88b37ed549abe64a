#!/usr/bin/env python3
"""The Docker image serves the web viewer, checked without a Docker engine. docker/Dockerfile's
viewer stage is replayed in a temp folder: its COPY lines from this checkout (minus what
Dockerfile.dockerignore leaves out of the build context), its RUN lines except the package
install, which must go through scripts/install-deps.sh viewer (node and npm come from this
machine). The runtime stage's files are then laid out from its COPY --from lines, with the
binary under test as the build stage's dupin-server, and that binary is started there with the
image's ENV and no DUPIN_VIEWER_DIR: it must say that it serves /viewer/ from the copied folder
and serve every file of it, and every file the page refers to must be one of them.

DUPIN_SERVER_BIN: the dupin-server to run (default build/server/dupin-server). DUPIN_REPO: check
another checkout's Dockerfile and build context (default: this one)."""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from deploy_files import Checks, Dockerfile, start_server  # noqa: E402

REPO = os.environ.get("DUPIN_REPO") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
check = Checks()


def ignore_patterns():
    """Dockerfile.dockerignore as regexes over context-relative paths (Docker's syntax: `*` within
    a path segment, `**` across segments; a match on a folder leaves out everything in it)."""
    out = []
    for line in open(os.path.join(REPO, "docker", "Dockerfile.dockerignore")):
        p = line.strip()
        if not p or p.startswith("#"):
            continue
        if p.startswith("!"):
            raise SystemExit("FAIL Dockerfile.dockerignore: exceptions (!) are not replayed here")
        rx = re.escape(p.strip("/")).replace(r"\*\*/", "(.*/)?").replace(r"\*\*", ".*").replace(r"\*", "[^/]*").replace(r"\?", "[^/]")
        out.append(re.compile(rx + "$"))
    return out


def ignored(rel, patterns):
    parts = rel.split("/")
    return any(p.match("/".join(parts[:i])) for p in patterns for i in range(1, len(parts) + 1))


def copy_into_stage(args, workdir, root, patterns):
    """COPY <src>... <dest> from the build context into the stage's file system at root."""
    *srcs, dest = [a for a in args if not a.startswith("--")]
    into_dir = dest.endswith("/") or len(srcs) > 1
    dest = os.path.join(root, os.path.join(workdir, dest).lstrip("/"))
    for src in srcs:
        path = os.path.join(REPO, src)
        if not check(os.path.exists(path) and not ignored(src.strip("/"), patterns),
                     "COPY %s: in the build context" % src):
            continue
        if os.path.isdir(path):  # Docker copies a folder's contents, not the folder
            for d, _, files in os.walk(path):
                for f in files:
                    rel = os.path.relpath(os.path.join(d, f), REPO)
                    if not ignored(rel, patterns):
                        target = os.path.join(dest, os.path.relpath(os.path.join(d, f), path))
                        os.makedirs(os.path.dirname(target), exist_ok=True)
                        shutil.copy2(os.path.join(d, f), target)
        else:
            target = os.path.join(dest, os.path.basename(src)) if into_dir else dest
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(path, target)


def replay_viewer_stage(stage, root):
    """Runs the stage's COPY/WORKDIR/RUN lines in root; False when a step fails."""
    patterns, workdir = ignore_patterns(), "/"
    for line in stage["lines"]:
        word, _, rest = line.partition(" ")
        word = word.upper()
        if word == "WORKDIR":
            workdir = os.path.join(workdir, rest.strip())
            os.makedirs(os.path.join(root, workdir.lstrip("/")), exist_ok=True)
        elif word == "COPY":
            if not check("--from" not in rest, "viewer stage COPY takes only the build context (%s)" % rest):
                return False
            copy_into_stage(shlex.split(rest), workdir, root, patterns)
        elif word == "RUN":
            if "install-deps.sh" in rest or "apt-get" in rest:
                check(re.search(r"scripts/install-deps\.sh\s+viewer\b", rest) is not None and "apt-get" not in rest,
                      "viewer stage installs its packages with scripts/install-deps.sh viewer (not replayed: node is here)")
                continue
            # Only paths inside the stage can be replayed; an absolute one would touch this machine.
            if not check(not any(t.startswith("/") for t in shlex.split(rest)), "viewer stage RUN uses relative paths: %s" % rest):
                return False
            r = subprocess.run(["bash", "-ec", rest], cwd=os.path.join(root, workdir.lstrip("/")),
                               capture_output=True, text=True)
            if not check(r.returncode == 0, "viewer stage RUN %s%s" % (rest, "" if r.returncode == 0 else "\n" + r.stdout + r.stderr)):
                return False
        elif word not in ("ENV", "ARG", "LABEL"):
            check(False, "viewer stage: %s cannot be replayed" % word)
            return False
    return True


def lay_out_runtime(runtime, stages, binary, root):
    """The runtime stage's COPY --from files at root; returns the binary's path there."""
    exe = None
    for args in Dockerfile.instructions(runtime, "COPY"):
        m = re.match(r"--from=(\S+)\s+(\S+)\s+(\S+)$", args)
        if not m:
            continue
        src_stage, src, dest = m.groups()
        target = os.path.join(root, dest.lstrip("/"))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        if src_stage == "build" and src.endswith("/dupin-server"):
            shutil.copy2(binary, target)
            exe = target
        elif src_stage in stages:
            src_path = os.path.join(stages[src_stage], src.lstrip("/"))
            if check(os.path.isdir(src_path), "runtime COPY --from=%s %s: the stage made it" % (src_stage, src)):
                shutil.copytree(src_path, target)
        else:
            check(False, "runtime COPY --from=%s %s: no such stage here" % (src_stage, src))
    check(exe is not None, "runtime stage copies dupin-server from the build stage")
    return exe


def page_references(html):
    """Local files index.html loads: src/href attributes and the import map's targets."""
    refs = re.findall(r'(?:src|href)="([^"]+)"', html)
    m = re.search(r'<script type="importmap">(.*?)</script>', html, re.S)
    if m:
        refs += list(json.loads(m.group(1)).get("imports", {}).values())
    return sorted({r.split("?")[0].split("#")[0] for r in refs if not re.match(r"^([a-z]+:|//|#)", r)})


def serve_and_check(exe, image_env, viewer):
    env = {k: v for k, v in os.environ.items() if k != "DUPIN_VIEWER_DIR"}
    env.update(image_env)
    env.update(DUPIN_WORKERS="1", DUPIN_LOG_FORMAT="none")
    log = tempfile.TemporaryFile(mode="w+")
    proc, base = start_server(exe, env, stdout=log, stderr=log)
    try:
        log.seek(0)
        startup = log.read()
        want = "viewer: /viewer/ served from %s (next to the executable)" % os.path.realpath(viewer)
        check(want in startup, "startup says: %s%s" % (want, "" if want in startup else "\n       got: " + startup.strip()))
        files = sorted(os.path.relpath(os.path.join(d, f), viewer) for d, _, fs in os.walk(viewer) for f in fs)
        bad = []
        for rel in files:
            try:
                with urllib.request.urlopen(base + "/viewer/" + rel, timeout=5) as r:
                    same = r.read() == open(os.path.join(viewer, rel), "rb").read()
                    js_ok = not rel.endswith(".js") or r.headers.get("Content-Type", "").startswith("text/javascript")
                    if not (same and js_ok):
                        bad.append(rel)
            except OSError as e:
                bad.append("%s (%s)" % (rel, e))
        check(len(files) > 0 and not bad, "GET /viewer/<file> serves all %d files of the image's viewer, scripts as "
              "JavaScript%s" % (len(files), "; wrong: " + ", ".join(bad) if bad else ""))
        with urllib.request.urlopen(base + "/viewer/", timeout=5) as r:
            index = r.read().decode()
        check(index == open(os.path.join(viewer, "index.html")).read(), "GET /viewer/ is the viewer's index.html")
        # An import-map prefix ("three/addons/": "./vendor/three/examples/jsm/") names a folder.
        missing = [ref for ref in page_references(index)
                   if not (os.path.isdir if ref.endswith("/") else os.path.isfile)(os.path.normpath(os.path.join(viewer, ref)))]
        check(not missing, "every file index.html loads is in the image (%s)" % (", ".join(missing) or "all there"))
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def main():
    binary = os.environ.get("DUPIN_SERVER_BIN") or os.path.join(REPO, "build", "server", "dupin-server")
    if not check(os.access(binary, os.X_OK), "dupin-server binary at %s (DUPIN_SERVER_BIN)" % binary):
        return check.exit_code("image viewer")
    dockerfile = Dockerfile(open(os.path.join(REPO, "docker", "Dockerfile")).read())
    viewer_stage, runtime = dockerfile.stage("viewer"), dockerfile.stage("runtime")
    check(viewer_stage is not None, "Dockerfile has a viewer stage (FROM ... AS viewer)")
    check(runtime is not None, "Dockerfile has a runtime stage (FROM ... AS runtime)")
    if not (viewer_stage and runtime):
        return check.exit_code("image viewer")
    runs = " ".join(Dockerfile.instructions(viewer_stage, "RUN"))
    check(re.search(r"npm ci\b[^&]*--omit=dev", runs) is not None and "npm run build" in runs,
          "viewer stage runs npm ci --omit=dev (three.js, no test tools) and npm run build")
    with tempfile.TemporaryDirectory(prefix="dupin-image-") as tmp:
        stage_root, runtime_root = os.path.join(tmp, "viewer"), os.path.join(tmp, "runtime")
        if replay_viewer_stage(viewer_stage, stage_root):
            exe = lay_out_runtime(runtime, {"viewer": stage_root}, binary, runtime_root)
            copied = [os.path.join(runtime_root, a.split()[-1].lstrip("/")) for a in Dockerfile.instructions(runtime, "COPY")
                      if a.startswith("--from=viewer")]
            check(len(copied) == 1 and os.path.isfile(os.path.join(copied[0], "index.html")),
                  "the runtime stage has the built viewer (index.html) at %s"
                  % ", ".join(os.path.relpath(c, runtime_root) for c in copied))
            if exe and copied:
                serve_and_check(exe, dockerfile.env(runtime), copied[0])
    return check.exit_code("image viewer")


if __name__ == "__main__":
    sys.exit(main())
