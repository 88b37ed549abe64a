"""Readers for the deployment files the tests/deploy checks share: docker/Dockerfile's stages,
ARGs and ENV, Docker/compose ${VAR} expansion, Kubernetes quantities, durations and memory
sizes, the sizing rule of docker/k8s/README.md, and a check() that prints ok/FAIL lines."""
import re
import socket
import subprocess
import time
import urllib.request

# --- ok / FAIL lines -------------------------------------------------------------------------

class Checks:
    def __init__(self):
        self.failures = []

    def __call__(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            self.failures.append(what)
        return ok

    def exit_code(self, name):
        if self.failures:
            print("%d %s check(s) failed" % (len(self.failures), name))
            return 1
        print("1 passed, 0 failed")
        return 0


# --- Dockerfile --------------------------------------------------------------------------------

class Dockerfile:
    """Global ARGs (before the first FROM) and the stages, each with its instructions."""

    def __init__(self, text):
        joined = re.sub(r"\\\n", " ", text)  # continuation lines
        lines = [l.strip() for l in joined.splitlines()]
        lines = [l for l in lines if l and not l.startswith("#")]
        self.args = {}  # global ARG name -> default ("" when none)
        self.stages = []  # {"from": image expression, "name": stage name, "lines": [instructions]}
        for l in lines:
            word = l.split(None, 1)[0].upper()
            if word == "FROM":
                m = re.match(r"FROM\s+(?:--platform=\S+\s+)?(\S+)(?:\s+AS\s+(\S+))?\s*$", l, re.I)
                self.stages.append({"from": m.group(1) if m else l, "name": (m.group(2) if m else None), "lines": []})
            elif self.stages:
                self.stages[-1]["lines"].append(l)
            elif word == "ARG":
                name, _, default = l.split(None, 1)[1].partition("=")
                self.args[name.strip()] = default.strip().strip('"')

    def stage(self, name):
        return next((s for s in self.stages if s["name"] == name), None)

    @staticmethod
    def instructions(stage, word):
        """The arguments of every `word` instruction of the stage (e.g. "COPY", "RUN")."""
        return [l.split(None, 1)[1] if " " in l else "" for l in stage["lines"] if l.split(None, 1)[0].upper() == word]

    def env(self, stage):
        """ENV name=value pairs of a stage, in order."""
        out = {}
        for e in self.instructions(stage, "ENV"):
            out.update(re.findall(r"([A-Za-z_][A-Za-z0-9_]*)=(\S*)", e))
        return out


# --- ${VAR} expansion, as Docker and compose do it ----------------------------------------------

def expand(text, env):
    """${VAR}, ${VAR:-word}, ${VAR:+word} (word expanded in turn), $VAR. Unset = ""."""
    out, i = [], 0
    while i < len(text):
        if text.startswith("${", i):
            depth, j = 1, i + 2
            while j < len(text) and depth:
                if text.startswith("${", j):
                    depth, j = depth + 1, j + 2
                else:
                    depth, j = depth - (text[j] == "}"), j + 1
            if depth:
                raise ValueError("unclosed ${ in %r" % text)
            body = text[i + 2:j - 1]
            m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)(?:(:?[-+])(.*))?$", body, re.S)
            if not m:
                raise ValueError("cannot expand ${%s}" % body)
            name, op, word = m.group(1), m.group(2), m.group(3) or ""
            value = env.get(name, "")
            if op in (":-", "-"):
                out.append(value if value else expand(word, env))
            elif op in (":+", "+"):
                out.append(expand(word, env) if value else "")
            else:
                out.append(value)
            i = j
        elif text[i] == "$" and re.match(r"[A-Za-z_]", text[i + 1:i + 2]):
            m = re.match(r"[A-Za-z_][A-Za-z0-9_]*", text[i + 1:])
            out.append(env.get(m.group(0), ""))
            i += 1 + len(m.group(0))
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


def variables(text):
    """Every variable name a ${...} or $NAME expression in text refers to."""
    return set(re.findall(r"\$\{?([A-Za-z_][A-Za-z0-9_]*)", text))


# --- sizes and durations ------------------------------------------------------------------------

_K8S_SUFFIX = {"": 1, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "P": 1e15, "E": 1e18,
               "Ki": 2 ** 10, "Mi": 2 ** 20, "Gi": 2 ** 30, "Ti": 2 ** 40, "Pi": 2 ** 50, "Ei": 2 ** 60}
K8S_QUANTITY = re.compile(r"^([0-9]+(?:\.[0-9]+)?)(m|k|M|G|T|P|E|Ki|Mi|Gi|Ti|Pi|Ei)?$")


def k8s_quantity(q):
    """A Kubernetes quantity ("2", 2, "500m", "8Gi") as a number; None if it is not one."""
    if isinstance(q, bool):
        return None
    if isinstance(q, (int, float)):
        return float(q)
    m = K8S_QUANTITY.match(str(q))
    return float(m.group(1)) * _K8S_SUFFIX[m.group(2) or ""] if m else None


def docker_bytes(s):
    """A Docker memory size ("8g", "512m", "8gb", 1024) in bytes (binary units, as Docker reads
    them); None if it is not one."""
    m = re.match(r"^([0-9]+(?:\.[0-9]+)?)\s*([bkmgt]?)b?$", str(s).strip().lower())
    return float(m.group(1)) * 1024 ** "bkmgt".index(m.group(2) or "b") if m else None


def duration_s(s):
    """A compose duration ("310s", "5m", "1m30s", "1h") or plain seconds; None if it is not one."""
    s = str(s).strip()
    if re.match(r"^[0-9]+(\.[0-9]+)?$", s):
        return float(s)
    parts = re.findall(r"([0-9]+(?:\.[0-9]+)?)(h|ms|m|s|us)", s)
    if not parts or "".join(a + b for a, b in parts) != s:
        return None
    unit = {"h": 3600, "m": 60, "s": 1, "ms": 1e-3, "us": 1e-6}
    return sum(float(a) * unit[b] for a, b in parts)


# --- the service's settings and the sizing rule ---------------------------------------------------

def drain_s(env):
    """How long dupin-server drains after SIGTERM (DUPIN_DRAIN_TIMEOUT_S, 0 = DUPIN_TIMEOUT_S + 5)."""
    d = float(env.get("DUPIN_DRAIN_TIMEOUT_S", "0") or 0)
    return d if d > 0 else float(env.get("DUPIN_TIMEOUT_S", "300")) + 5


def sizing_rule(k8s_readme):
    """(bytes per triangle per worker, bytes per pod) as docker/k8s/README.md states the rule
    ("Plan for **4 kB per triangle per worker** plus 100 MB per pod"), in binary units; None if
    the README does not state it."""
    m = re.search(r"\*\*(\d+) kB per triangle per worker\*\* plus (\d+) MB per pod", k8s_readme)
    return (int(m.group(1)) * 1024, int(m.group(2)) * 2 ** 20) if m else None


def memory_needed(rule, workers, max_faces):
    per_triangle, per_pod = rule
    return workers * per_triangle * max_faces + per_pod


def gib(b):
    return "%.2f GiB" % (b / 2 ** 30)


def start_server(binary, env, **popen):
    """dupin-server on a free loopback port with `env` (DUPIN_HOST and DUPIN_PORT set here):
    (process, base URL) once /livez answers (or after 10 s; the caller's checks then fail)."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    proc = subprocess.Popen([binary], env=dict(env, DUPIN_HOST="127.0.0.1", DUPIN_PORT=str(port)), **popen)
    base = "http://127.0.0.1:%d" % port
    for _ in range(100):
        try:
            urllib.request.urlopen(base + "/livez", timeout=1).read()
            break
        except OSError:
            time.sleep(0.1)
    return proc, base
