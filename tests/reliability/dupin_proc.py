"""Shared helpers for the reliability tests: a real dupin-server process on a loopback
port the kernel picks, plain-stdlib HTTP, /proc memory readings. Python stdlib only."""
import http.client
import json
import os
import re
import signal
import subprocess
import threading
import time


class Server:
    """dupin-server on 127.0.0.1, --port 0 (the port is read from its first stderr line)."""

    def __init__(self, binary, *flags, env=None):
        e = dict(os.environ)
        e.update(env or {})
        self.proc = subprocess.Popen([binary, "--bind", "127.0.0.1", "--port", "0", "--log-format", "json", *flags],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace",
                                     env=e)
        line = self.proc.stderr.readline()
        m = re.search(r"listening on [^:]+:(\d+)", line)
        if not m:
            self.proc.kill()
            raise RuntimeError("dupin-server did not start: " + line + self.proc.stderr.read())
        self.port = int(m.group(1))
        self.log = []
        self._reader = threading.Thread(target=self._drain, daemon=True)
        self._reader.start()

    def _drain(self):
        for line in self.proc.stderr:
            self.log.append(line)

    def alive(self):
        return self.proc.poll() is None

    def request(self, method, path, data=None, headers=None, timeout=60):
        """(status, headers, body); raises on a connection error or the client timeout."""
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            c.request(method, path, body=data, headers=headers or {})
            r = c.getresponse()
            return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
        finally:
            c.close()

    def metric(self, series):
        _, _, text = self.request("GET", "/metrics", timeout=10)
        total, found = 0.0, False
        for line in text.decode().splitlines():
            if line.startswith(series + " ") or (line.startswith(series + "{") and "{" not in series):
                total += float(line.split()[-1])
                found = True
        return total if found else -1.0

    def wait_metric(self, series, pred, timeout=10.0):
        end = time.time() + timeout
        v = self.metric(series)
        while time.time() < end and not pred(v):
            time.sleep(0.02)
            v = self.metric(series)
        return v

    def rss_kb(self):
        with open("/proc/%d/status" % self.proc.pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return -1

    def stop(self, timeout=30):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def check_result(body):
    """Parses a 200 JSON remesh answer and checks it is a valid mesh; returns the JSON or raises
    AssertionError saying what is wrong."""
    j = json.loads(body)
    V = j["mesh"]["vertices"]
    F = j["mesh"]["faces"]
    assert len(F) > 0, "no faces in the result"
    for v in V:
        assert len(v) == 3 and all(isinstance(c, (int, float)) and abs(c) < float("inf") for c in v), "bad vertex %r" % (v,)
    for f in F:
        assert len(f) >= 3 and all(isinstance(i, int) and 0 <= i < len(V) for i in f), "bad face %r" % (f,)
    return j


def error_of(body):
    """error object of a JSON error answer, or raises AssertionError."""
    try:
        j = json.loads(body)
    except ValueError:
        raise AssertionError("error body is not JSON: %r" % body[:200])
    assert isinstance(j, dict) and isinstance(j.get("error"), dict), "no error object: %r" % body[:200]
    e = j["error"]
    assert e.get("code") and e.get("message"), "error without code/message: %r" % e
    return e
