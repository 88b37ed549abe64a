"""Starts a real dupin-server on a free loopback port for the client tests and stops it again.

The binary is $DUPIN_SERVER_BIN or <repo>/build/server/dupin-server; a missing binary is a test
FAILURE (CI builds the server before running these tests), never a skip."""
import math
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "clients", "python"))


def server_binary():
    path = os.environ.get("DUPIN_SERVER_BIN") or os.path.join(REPO, "build", "server", "dupin-server")
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise AssertionError(
            "dupin-server binary not found at {} (build the `dupin-server` target first, or set "
            "DUPIN_SERVER_BIN)".format(path))
    return path


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class TestServer:
    """with TestServer(workers=1, queue=0) as srv: srv.url ..."""

    def __init__(self, **env):
        self.env = {"DUPIN_LOG_FORMAT": "text"}
        self.env.update({"DUPIN_" + k.upper(): str(v) for k, v in env.items()})
        self.proc = None
        self.log = None

    def __enter__(self):
        binary = server_binary()
        self.port = free_port()
        self.url = "http://127.0.0.1:{}".format(self.port)
        env = dict(os.environ)
        env.update(self.env)
        env["DUPIN_HOST"] = "127.0.0.1"
        env["DUPIN_PORT"] = str(self.port)
        self.log = tempfile.NamedTemporaryFile(prefix="dupin-server-", suffix=".log", delete=False)
        self.proc = subprocess.Popen([binary], env=env, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 30
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError("dupin-server exited with {} at start:\n{}".format(
                    self.proc.returncode, self.log_text()))
            try:
                with urllib.request.urlopen(self.url + "/livez", timeout=1) as r:
                    if r.status == 200:
                        return self
            except OSError:
                time.sleep(0.1)
        self.__exit__(None, None, None)
        raise AssertionError("dupin-server did not answer /livez within 30 s:\n" + self.log_text())

    def log_text(self):
        self.log.flush()
        with open(self.log.name, "r", errors="replace") as f:
            return f.read()[-4000:]

    def __exit__(self, *exc):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.log is not None:
            self.log.close()
            os.unlink(self.log.name)
        return False


def height_field(n=12, size=10.0, kind="saddle"):
    """A triangulated (n+1)^2 grid over [-size/2, size/2]^2 lifted to a saddle, a dome or a roof
    (a gable of slope 0.5: a 53 degree crease along y = 0, a grid line for even n); returns
    (vertices, faces). 2 n^2 triangles, consistent orientation."""
    verts, faces = [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x = size * (i / n - 0.5)
            y = size * (j / n - 0.5)
            if kind == "saddle":
                z = 0.15 * (x * x - y * y) / size
            elif kind == "roof":
                z = 0.5 * (size / 2 - abs(y))
            else:
                z = math.sqrt(max(0.0, (1.2 * size) ** 2 - x * x - y * y)) - 1.2 * size
            verts.append([x, y, z])
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 1, a + n + 2
            faces.append([a, b, d])
            faces.append([a, d, c])
    return verts, faces


def run_cli(server_url, *args, client_dir=None):
    """`python -m dupin_client --server URL ARGS...` with the client on PYTHONPATH; the
    CompletedProcess (text output captured)."""
    import subprocess
    import sys
    client_dir = client_dir or os.path.join(REPO, "clients", "python")
    env = dict(os.environ, PYTHONPATH=client_dir)
    return subprocess.run([sys.executable, "-m", "dupin_client", "--server", server_url] + list(args),
                          env=env, capture_output=True, text=True, timeout=120)
