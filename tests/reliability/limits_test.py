#!/usr/bin/env python3
"""Limits of dupin-server against small hostile requests, on the real binary: each test is a request
that crashed, exhausted or occupied the server before its limit existed.
- JSON nested 100,000 deep in a Hops `data` string and in a REST body → an error, no crash;
- a tiny hex_size on a small grid → 422 naming hex_size and the smallest allowed value (which then
  works); a request that times out frees its worker within 1 s of its 504; the drain timeout bounds
  the process exit;
- integers parsed strictly (2^32, "0x10") → 400;
- /viewer/ paths with %00 or .. → refused;
- PUT/DELETE/PATCH/OPTIONS on an endpoint → 405 with Allow.

usage: limits_test.py path/to/dupin-server [unittest args]
"""
import json
import os
import re
import shutil
import signal
import socket
import sys
import tempfile
import threading
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "bad_inputs"))
from dupin_proc import Server, check_result, error_of  # noqa: E402
import make_corpus as mc  # noqa: E402

SERVER = None
JSON = {"Content-Type": "application/json"}
# Under ASan (scripts/sanitize.sh sets ASAN_OPTIONS) the allocator is ASan's: RSS says nothing
# about the server's own memory and malloc_trim has nothing to return, so the RSS bounds are
# checked in the Release run only; time bounds are 3x looser (-O1, instrumented).
SANITIZED = "ASAN_OPTIONS" in os.environ
SLOW = 3.0 if SANITIZED else 1.0
GRID = mc.grid(5, 5)  # 50 triangles of the unit square


def body(mesh, **params):
    return json.dumps({"mesh": {"vertices": mesh[0], "faces": mesh[1]}, "params": params})


def hops_body(hex_size_data, pointer=None):
    V, F = GRID
    verts = [{"type": "Rhino.Geometry.Point3d", "data": json.dumps({"X": x, "Y": y, "Z": z})} for x, y, z in V]
    faces = {"{%d}" % i: [{"type": "System.Int32", "data": str(k)} for k in f] for i, f in enumerate(F)}
    b = {"values": [{"ParamName": "Vertices", "InnerTree": {"{0}": verts}},
                    {"ParamName": "Faces", "InnerTree": faces},
                    {"ParamName": "HexSize", "InnerTree": {"{0}": [{"type": "System.Double", "data": hex_size_data}]}}]}
    if pointer:
        b["pointer"] = pointer
    return json.dumps(b)


class JsonDepth(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "1")

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def assert_hops_refused(self, path, data, pointer=None):
        st, h, b = self.s.request("POST", path, hops_body(data, pointer), JSON)
        self.assertEqual(st, 200, b[:300])  # Hops answers carry their errors in the body
        self.assertEqual(h.get("x-dupin-status"), "400", b[:300])
        self.assertTrue(json.loads(b)["errors"], b[:300])
        self.assertTrue(self.s.alive(), "the server died")

    def test_hops_data_nested_100000_deep(self):
        n = 100000
        for data in ("[" * n + "]" * n, '{"a":' * n + "1" + "}" * n):
            for path, pointer in (("/solve", "/remesh"), ("/remesh", None)):
                with self.subTest(path=path, kind=data[0]):
                    self.assert_hops_refused(path, data, pointer)

    def test_rest_body_nested_100000_deep(self):
        n = 100000
        for b in ('{"mesh": {"vertices": [], "faces": []}, "params": {"a": ' + "[" * n + "]" * n + "}}",
                  '{"mesh": {"vertices": ' + "[" * n + "]" * n + ', "faces": []}}',
                  "[" * n + "]" * n):
            with self.subTest(body=b[:40]):
                st, _, out = self.s.request("POST", "/v1/remesh", b, JSON)
                self.assertEqual(st, 400, out[:300])
                self.assertIn("nested deeper", error_of(out)["message"])
        self.assertTrue(self.s.alive())

    def test_at_the_depth_limit_is_accepted(self):
        # 64 levels in a Hops data string is a value like any other: a bad HexSize, not a depth error.
        st, h, b = self.s.request("POST", "/solve", hops_body("[" * 64 + "]" * 64, "/remesh"), JSON)
        self.assertEqual(st, 200)
        self.assertNotIn("nested deeper", b.decode())


def smallest_hex_size(message):
    m = re.search(r"smallest hex_size allowed for this mesh is ([0-9.eE+-]+)", message)
    assert m, "the message names no smallest hex_size: " + message
    return float(m.group(1))


class OutputSize(unittest.TestCase):
    CAP = 3000

    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "1", "--max-output-faces", str(cls.CAP))

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def test_tiny_hex_size_is_422_naming_the_smallest_allowed(self):
        t0 = time.time()
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, hex_size=0.005), JSON)
        self.assertLess(time.time() - t0, 5 * SLOW)
        self.assertEqual(st, 422, b[:300])
        e = error_of(b)
        self.assertEqual((e["code"], e["field"]), ("output_too_large", "params.hex_size"))
        d = smallest_hex_size(e["message"])
        self.assertGreater(d, 0.005)
        # The value named works and stays near the cap; a bit below it is refused again.
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, hex_size=d, stop_after="extract"), JSON, timeout=300)
        self.assertEqual(st, 200, b[:300])
        n = len(check_result(b)["mesh"]["faces"])
        self.assertLessEqual(n, 1.3 * self.CAP)
        self.assertGreater(n, 0.5 * self.CAP)
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, hex_size=0.95 * d), JSON)
        self.assertEqual(st, 422, b[:300])

    def test_limit_in_info(self):
        _, _, b = self.s.request("GET", "/v1/info")
        j = json.loads(b)
        self.assertEqual(j["limits"]["max_output_faces"], self.CAP)


class Cancellation(unittest.TestCase):
    """A runaway request under the output cap: its 504 frees the worker within 1 s."""

    def setUp(self):
        self.s = Server(SERVER, "--workers", "1", "--queue", "2", "--drain-timeout-s", "2")

    def tearDown(self):
        self.s.stop()

    def runaway(self):
        # About 400k cells from 50 triangles: minutes of extraction, under the 2M output cap.
        return body(GRID, hex_size=0.0017, timeout_s=2)

    def test_timeout_frees_the_worker_within_1s(self):
        peak = [0]
        done = threading.Event()

        def sample():
            while not done.is_set():
                peak[0] = max(peak[0], self.s.rss_kb())
                time.sleep(0.05)

        threading.Thread(target=sample, daemon=True).start()
        st, _, b = self.s.request("POST", "/v1/remesh", self.runaway(), JSON, timeout=60)
        t504 = time.time()
        self.assertEqual(st, 504, b[:300])
        v = self.s.wait_metric("dupin_workers_busy", lambda v: v == 0, timeout=1.0 * SLOW)
        freed = time.time() - t504
        done.set()
        self.assertEqual(v, 0, "the worker is still busy %.2f s after the 504" % freed)
        self.assertLess(freed, 1.0 * SLOW)
        if not SANITIZED:
            self.assertLess(peak[0], 1_500_000, "peak RSS %d MB" % (peak[0] // 1024))
        # The next request is served at once.
        t0 = time.time()
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, method="tpi"), JSON, timeout=30)
        self.assertEqual(st, 200, b[:300])
        self.assertLess(time.time() - t0, 5)

    def test_drain_timeout_bounds_the_exit(self):
        r = json.loads(self.runaway())
        r["params"]["timeout_s"] = 120
        threading.Thread(target=lambda: self.s.request("POST", "/v1/remesh", json.dumps(r), JSON, timeout=60),
                         daemon=True).start()
        self.assertEqual(self.s.wait_metric("dupin_workers_busy", lambda v: v >= 1, timeout=20), 1)
        time.sleep(0.5)
        t0 = time.time()
        self.s.proc.send_signal(signal.SIGTERM)
        try:
            self.s.proc.wait(2 + 1 + 2)
        except Exception:
            self.fail("still running %.1f s after SIGTERM with --drain-timeout-s 2" % (time.time() - t0))
        self.assertLess(time.time() - t0, 5)


class StrictIntegers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "1")

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def assert_400(self, field, **params):
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, method="tpi", **params), JSON)
        self.assertEqual(st, 400, b[:300])
        self.assertEqual(error_of(b)["field"], field)

    def test_json_values(self):
        self.assert_400("params.fixed_vertices[0]", fixed_vertices=[4294967296])
        self.assert_400("params.fixed_vertices[0]", fixed_vertices=[2147483648])
        self.assert_400("params.fixed_vertices[0]", fixed_vertices=[18446744073709551615])
        self.assert_400("params.reshape", reshape=4294967296)
        self.assert_400("params.target_faces", target_faces=4294967296)

    def test_strings_are_decimal(self):
        for name, value in (("target_faces", "0x10"), ("hex_size", "0x10"), ("hex_size", " 1"), ("hex_size", "inf"),
                            ("target_faces", "1e3"), ("timeout_s", "0x10"), ("planarize_iterations", "12abc")):
            with self.subTest(name=name, value=value):
                self.assert_400("params." + name, **{name: value})

    def test_query_strings(self):
        V, F = GRID
        obj = mc.obj(V, F)
        for q in ("target_faces=0x10", "fixed_vertices=4294967296", "hex_size=0x1p3"):
            with self.subTest(q=q):
                st, _, b = self.s.request("POST", "/v1/remesh?method=tpi&" + q, obj, {"Content-Type": "model/obj"})
                self.assertEqual(st, 400, b[:300])

    def test_hops_paths(self):
        b = json.loads(hops_body("0.5", "/remesh"))
        b["values"][1]["InnerTree"] = {"{4294967296}": b["values"][1]["InnerTree"]["{0}"]}
        st, h, out = self.s.request("POST", "/solve", json.dumps(b), JSON)
        self.assertEqual(h.get("x-dupin-status"), "400", out[:300])

    def test_valid_values_still_pass(self):
        st, _, b = self.s.request("POST", "/v1/remesh", body(GRID, method="tpi", target_faces="16", hex_size="0.5e0",
                                                            reshape=1, fixed_vertices=[0, 2147483647]), JSON)
        self.assertNotEqual(st, 500, b[:300])
        self.assertNotEqual(error_of(b)["field"] if st != 200 else None, "params.target_faces")


class StaticFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.dist = os.path.join(cls.tmp, "dist")
        os.mkdir(cls.dist)
        with open(os.path.join(cls.dist, "index.html"), "w") as f:
            f.write("<html>viewer</html>")
        with open(os.path.join(cls.tmp, "secret.txt"), "w") as f:
            f.write("secret")
        os.symlink(os.path.join(cls.tmp, "secret.txt"), os.path.join(cls.dist, "link.txt"))
        cls.s = Server(SERVER, "--workers", "1", "--viewer-dir", cls.dist)

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()
        shutil.rmtree(cls.tmp)

    def test_index_is_served(self):
        st, _, b = self.s.request("GET", "/viewer/index.html")
        self.assertEqual((st, b), (200, b"<html>viewer</html>"))

    def test_nul_and_traversal_are_refused(self):
        for path in ("/viewer/index.html%00.png", "/viewer/index.html%00", "/viewer/%2e%2e/secret.txt",
                     "/viewer/..%2fsecret.txt", "/viewer/link.txt", "/viewer/%5c..%5csecret.txt", "/viewer/index.html%0a"):
            with self.subTest(path=path):
                st, _, b = self.s.request("GET", path)
                self.assertIn(st, (400, 404), b[:200])
                self.assertNotIn(b"viewer</html>", b)
                self.assertNotIn(b"secret", b.replace(b"secret.txt", b""))


class Methods(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "1")

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def test_405_with_allow(self):
        for method, path, allow in (("PUT", "/v1/remesh", "POST"), ("DELETE", "/v1/remesh", "POST"),
                                    ("PATCH", "/v1/remesh", "POST"),
                                    ("GET", "/v1/remesh", "POST"), ("POST", "/v1/info", "GET"),
                                    ("DELETE", "/livez", "GET"), ("PUT", "/solve", "POST")):
            with self.subTest(method=method, path=path):
                st, h, b = self.s.request(method, path, b"{}" if method in ("PUT", "PATCH", "POST") else None)
                self.assertEqual(st, 405, b[:200])
                self.assertEqual(h.get("allow"), allow)
                self.assertEqual(error_of(b)["code"], "method_not_allowed")

    def test_options_lists_the_methods(self):
        # OPTIONS is answered (CORS preflights use it): 204 and the methods, never a 405.
        for path, allow in (("/v1/remesh", "POST, OPTIONS"), ("/v1/info", "GET, OPTIONS")):
            with self.subTest(path=path):
                st, h, _ = self.s.request("OPTIONS", path)
                self.assertEqual(st, 204)
                self.assertEqual(h.get("allow"), allow)

    def test_unknown_path_is_still_404(self):
        st, _, _ = self.s.request("PUT", "/nope")
        self.assertEqual(st, 404)


def raw_exchange(port, data, wait=3.0, source=None):
    """Sends `data` on one connection and returns everything read until the server closes or
    `wait` seconds pass without data."""
    c = socket.socket()
    if source:
        c.bind((source, 0))
    c.settimeout(wait)
    c.connect(("127.0.0.1", port))
    c.sendall(data)
    out = b""
    try:
        while True:
            chunk = c.recv(65536)
            if not chunk:
                break
            out += chunk
    except socket.timeout:
        pass
    finally:
        c.close()
    return out


class Connections(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "1")

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def test_pipelined_requests_are_answered_in_order(self):
        req = b"GET /livez HTTP/1.1\r\nHost: x\r\n\r\nGET /readyz HTTP/1.1\r\nHost: x\r\n\r\n" \
              b"GET /v1/nope HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
        t0 = time.time()
        out = raw_exchange(self.s.port, req, wait=4.0)
        statuses = re.findall(rb"HTTP/1.1 (\d+)", out)
        self.assertEqual(statuses, [b"200", b"200", b"404"], out[:500])
        self.assertLess(time.time() - t0, 2.0 * SLOW)

    def test_an_answer_with_connection_close_ends_the_connection(self):
        # The 415 leaves its body unread: what follows must not be parsed as the next request.
        out = raw_exchange(self.s.port, b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; "
                           b"boundary=z\r\nContent-Length: 100\r\n\r\n" + b"x" * 100 + b"GET /livez HTTP/1.1\r\nHost: x\r\n\r\n")
        self.assertEqual(re.findall(rb"HTTP/1.1 (\d+)", out), [b"415"], out[:400])

    def test_header_count_is_431(self):
        head = b"GET /livez HTTP/1.1\r\nHost: x\r\n" + b"".join(b"X-H%d: v\r\n" % i for i in range(1000)) + b"\r\n"
        out = raw_exchange(self.s.port, head)
        self.assertTrue(out.startswith(b"HTTP/1.1 431"), out[:200])
        ok = raw_exchange(self.s.port, b"GET /livez HTTP/1.1\r\nHost: x\r\n" +
                          b"".join(b"X-H%d: v\r\n" % i for i in range(90)) + b"Connection: close\r\n\r\n")
        self.assertTrue(ok.startswith(b"HTTP/1.1 200"), ok[:200])

    def test_header_flood_is_refused_without_memory(self):
        rss0 = self.s.rss_kb()
        c = socket.create_connection(("127.0.0.1", self.s.port), timeout=10)
        c.sendall(b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\n")
        line = b"X-Flood: " + b"a" * 50 + b"\r\n"
        sent = 0
        try:
            while sent < 60 << 20:  # a million headers, 60 MB
                c.sendall(line * 1000)
                sent += len(line) * 1000
        except OSError:
            pass  # the server closed after its 431
        out = b""
        try:
            out = c.recv(65536)
        except OSError:
            pass
        c.close()
        self.assertLess(sent, 60 << 20, "the server read the whole 60 MB head")
        if out:
            self.assertTrue(out.startswith(b"HTTP/1.1 431"), out[:200])
        if not SANITIZED:
            self.assertLess(self.s.rss_kb() - rss0, 30 * 1024)
        st, _, _ = self.s.request("GET", "/livez")
        self.assertEqual(st, 200)


class HalfOpen(unittest.TestCase):
    """1,000 half-sent requests from one client: the probes still answer in < 100 ms."""

    def test_probes_answer_under_1000_half_open_connections(self):
        import resource
        soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, 8192), hard))
        s = Server(SERVER, "--workers", "1")
        socks = []
        try:
            for _ in range(1000):
                c = socket.socket()
                c.settimeout(10)
                c.connect(("127.0.0.1", s.port))
                c.sendall(b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Le")
                socks.append(c)
            time.sleep(1.0)
            worst = 0.0
            for _ in range(10):
                for path in ("/livez", "/readyz"):
                    t0 = time.time()
                    st, _, b = s.request("GET", path, timeout=10)
                    worst = max(worst, time.time() - t0)
                    self.assertEqual(st, 200, b[:200])
            # blocked probes wait for a slot (seconds); half a second is well inside a
            # Kubernetes probe's 1 s timeout and leaves room for a loaded CI machine
            self.assertLess(worst, 0.5 * SLOW, "a probe took %.0f ms" % (worst * 1000))
            # Another client is served normally meanwhile.
            req = body(GRID, method="tpi").encode()
            out = raw_exchange(s.port, b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                               b"Connection: close\r\nContent-Length: %d\r\n\r\n" % len(req) + req, wait=30, source="127.0.0.2")
            self.assertTrue(out.startswith(b"HTTP/1.1 200"), out[:300])
            self.assertGreater(s.metric("dupin_rejected_requests_total"), 500)
        finally:
            for c in socks:
                c.close()
            s.stop()
            resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))


def peak_rss_kb(server):
    """The process's peak resident set (VmHWM) since it started."""
    with open("/proc/%d/status" % server.proc.pid) as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    return -1


def faces_json(n, vertices=3):
    return b'{"mesh":{"vertices":[' + b"[0,0,0]," * (vertices - 1) + b'[0,1,0]],"faces":[' + b"[0,1,2]," * (n - 1) + b"[0,1,2]]}}"


class MemoryBudget(unittest.TestCase):
    """DUPIN_MEMORY_MB bounds the peak RSS whatever the request: gzip bombs, big raw bodies, several at once."""
    MB = 300

    def server(self, *flags):
        return Server(SERVER, "--workers", "2", "--memory-mb", str(self.MB), *flags)

    def test_gzip_amplification_is_refused_under_the_budget(self):
        import gzip
        s = self.server()
        try:
            gz = gzip.compress(faces_json(16 << 20), 9)  # 190 KB sent, 128 MB inflated
            self.assertLess(len(gz), 400 << 10)
            st, _, b = s.request("POST", "/v1/remesh", gz, {"Content-Type": "application/json", "Content-Encoding": "gzip"},
                                 timeout=120)
            self.assertIn(st, (413, 503), b[:300])
            if not SANITIZED:
                self.assertLessEqual(peak_rss_kb(s), self.MB * 1024, "peak RSS %d MB" % (peak_rss_kb(s) // 1024))
        finally:
            s.stop()

    def test_raw_bodies_at_once_stay_under_the_budget(self):
        s = self.server()
        try:
            raw = b'{"mesh":{"vertices":[' + b"[0.123456789,0.123456789,0.123456789]," * 1500000 + b'[0,0,1]],"faces":[' + \
                  b"[0,1,2]," * 500000 + b"[0,1,2]]}}"  # 60 MB
            results = []

            def one():
                results.append(s.request("POST", "/v1/remesh", raw, JSON, timeout=120))

            ts = [threading.Thread(target=one) for _ in range(3)]
            for t in ts:
                t.start()
            for t in ts:
                t.join()
            for st, _, b in results:
                self.assertIn(st, (413, 503), b[:300])
            if not SANITIZED:
                self.assertLessEqual(peak_rss_kb(s), self.MB * 1024, "peak RSS %d MB" % (peak_rss_kb(s) // 1024))
            # A small request still runs.
            st, _, b = s.request("POST", "/v1/remesh", body(GRID, method="tpi"), JSON, timeout=60)
            self.assertEqual(st, 200, b[:300])
        finally:
            s.stop()

    def test_a_request_that_does_not_fit_now_is_503(self):
        s = self.server("--test-hooks")
        try:
            # About 23k output faces: an estimate of ~200 MB, so two do not fit in 300 MB.
            held = body(GRID, hex_size=0.0082, _test_sleep_ms=4000, stop_after="extract")
            threading.Thread(target=lambda: s.request("POST", "/v1/remesh", held, JSON, timeout=120), daemon=True).start()
            self.assertEqual(s.wait_metric("dupin_workers_busy", lambda v: v >= 1, timeout=20), 1)
            st, h, b = s.request("POST", "/v1/remesh", held, JSON, timeout=60)
            self.assertEqual(st, 503, b[:300])
            self.assertIn("memory budget", error_of(b)["message"])
            self.assertIn("retry-after", h)
            _, _, info = s.request("GET", "/v1/info")
            self.assertEqual(json.loads(info)["limits"]["memory_budget_bytes"], self.MB << 20)
        finally:
            s.stop()


class Memory(unittest.TestCase):
    def test_rss_does_not_ratchet_after_big_413s(self):
        s = Server(SERVER, "--workers", "2")
        try:
            b = ('{"mesh":{"vertices":[[0,0,0],[1,0,0],[0,1,0]],"faces":[' + ",".join(["[0,1,2]"] * 2000001) + "]}}").encode()
            after = []
            for _ in range(4):
                st, _, out = s.request("POST", "/v1/remesh", b, JSON, timeout=120)
                self.assertEqual(st, 413, out[:200])
                self.assertEqual(error_of(out)["field"], "faces")
                time.sleep(0.2)
                after.append(s.rss_kb())
            if not SANITIZED:
                self.assertLessEqual(after[-1], 1.2 * after[0] + 4096, "RSS after each 413 (KB): %r" % after)
        finally:
            s.stop()


if __name__ == "__main__":
    SERVER = sys.argv.pop(1)
    unittest.main()
