#!/usr/bin/env python3
"""dupin-server binary integration tests: the real executable on a free loopback port,
configured by flags and environment; saturation, deadline, client disconnect, SIGTERM with
requests in flight. Python stdlib only; ctest runs it with the path of dupin-server.

usage: server_integration_test.py path/to/dupin-server [unittest args]
"""
import http.client
import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "reliability"))
import dupin_proc  # noqa: E402  (the shared server process helper)

SERVER = None  # set from argv

OCTAHEDRON = {
    "vertices": [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
    "faces": [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]],
}


def body(**params):
    p = {"method": "tpi"}
    p.update(params)
    return json.dumps({"mesh": OCTAHEDRON, "params": p})


class Server(dupin_proc.Server):
    """A dupin-server process on a port the kernel picks (dupin_proc.Server); requests default to
    a JSON body type and keep the headers' case."""

    def __init__(self, *flags, env=None):
        super().__init__(SERVER, *flags, env=env)

    def request(self, method, path, data=None, headers=None, timeout=60):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            h = {"Content-Type": "application/json"} if data is not None else {}
            h.update(headers or {})
            c.request(method, path, body=data, headers=h)
            r = c.getresponse()
            return r.status, dict(r.getheaders()), r.read()
        finally:
            c.close()

    def metric(self, series):
        _, _, text = self.request("GET", "/metrics")
        for line in text.decode().splitlines():
            if line.startswith(series + " "):
                return float(line.split()[-1])
        return -1.0

    def wait_metric(self, series, pred, timeout=5.0):
        end = time.time() + timeout
        while time.time() < end:
            v = self.metric(series)
            if pred(v):
                return v
            time.sleep(0.01)
        return self.metric(series)

    def stop(self):
        super().stop(20)
        self._reader.join(5)
        self.proc.stderr.close()


class Endpoints(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server("--workers", "2", "--queue", "2", "--test-hooks",
                       env={"DUPIN_MAX_FACES": "5000", "DUPIN_TIMEOUT_S": "30", "DUPIN_PORT": "1"})  # flag --port wins

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def test_config_from_env_and_flags(self):
        st, _, b = self.s.request("GET", "/v1/info")
        self.assertEqual(st, 200)
        limits = json.loads(b)["limits"]
        self.assertEqual(limits["max_faces"], 5000)
        self.assertEqual(limits["workers"], 2)
        self.assertEqual(limits["queue"], 2)
        self.assertEqual(limits["timeout_s"], 30)

    def test_every_endpoint(self):
        for path in ["/livez", "/readyz", "/v1/info", "/metrics", "/", "/remesh"]:
            st, _, _ = self.s.request("GET", path)
            self.assertEqual(st, 200, path)
        st, _, b = self.s.request("POST", "/v1/remesh", body())
        self.assertEqual(st, 200, b[:300])
        j = json.loads(b)
        self.assertEqual(len(j["mesh"]["faces"]), 6)  # dual of the octahedron: a cube
        st, h, b = self.s.request("POST", "/v1/remesh", body(), {"Accept": "model/obj"})
        self.assertEqual(st, 200)
        self.assertEqual(h["Content-Type"], "model/obj")
        self.assertEqual(h["X-Dupin-Faces"], "6")

    def test_every_error_status(self):
        cases = [
            (400, "/v1/remesh", "{", {}),
            (400, "/v1/remesh", body(nope=1), {}),
            (415, "/v1/remesh", "x", {"Content-Type": "image/png"}),
            (413, "/v1/remesh", " " * (65 << 20), {}),  # above the default 64 MB body limit
            (422, "/v1/remesh", json.dumps({"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]],
                                                     "faces": [[0, 1, 2], [0, 1, 3], [0, 1, 4]]},
                                            "params": {"method": "tpi"}}), {}),  # non-manifold edge
            (504, "/v1/remesh", body(timeout_s=0.2, _test_sleep_ms=10000), {}),
            (404, "/nothing", None, {}),
        ]
        for want, path, data, headers in cases:
            st, _, b = self.s.request("POST" if data is not None else "GET", path, data, headers)
            self.assertEqual(st, want, (path, b[:300]))
            err = json.loads(b)["error"]
            self.assertTrue(err["code"] and err["message"], err)
            self.assertIn("field", err)
            st, _, _ = self.s.request("GET", "/livez")
            self.assertEqual(st, 200)  # still serving

    def test_client_disconnect_frees_the_worker(self):
        before = max(0.0, self.s.metric('dupin_cancelled_jobs_total{reason="disconnect"}'))
        data = body(_test_sleep_ms=30000).encode()
        sock = socket.create_connection(("127.0.0.1", self.s.port))
        sock.sendall(b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: %d\r\n\r\n"
                     % len(data) + data)
        self.assertEqual(self.s.wait_metric("dupin_workers_busy", lambda v: v >= 1), 1)
        sock.close()
        self.assertGreaterEqual(self.s.wait_metric('dupin_cancelled_jobs_total{reason="disconnect"}',
                                                   lambda v: v >= before + 1), before + 1)
        self.assertEqual(self.s.wait_metric("dupin_workers_busy", lambda v: v == 0), 0)


class Saturation(unittest.TestCase):
    def test_more_slow_requests_than_workers_and_queue(self):
        s = Server("--workers", "1", "--queue", "1", "--test-hooks", "--retry-after-s", "3")
        try:
            results = []
            lock = threading.Lock()

            def one():
                try:
                    st, h, b = s.request("POST", "/v1/remesh", body(_test_sleep_ms=400), timeout=30)
                except Exception as e:  # a lost or hung request fails the test
                    st, h, b = -1, {}, str(e).encode()
                with lock:
                    results.append((st, h, b))

            threads = [threading.Thread(target=one) for _ in range(6)]
            for t in threads:
                t.start()
            for t in threads:
                t.join(60)
            self.assertEqual(len(results), 6)
            statuses = sorted(r[0] for r in results)
            self.assertNotIn(-1, statuses, results)
            self.assertGreaterEqual(statuses.count(200), 2)  # one running + one queued, at least
            self.assertGreaterEqual(statuses.count(503), 1)
            self.assertEqual(statuses.count(200) + statuses.count(503), 6)
            for st, h, b in results:
                if st == 503:
                    self.assertEqual(h.get("Retry-After"), "3")
                    self.assertEqual(json.loads(b)["error"]["code"], "busy")
                else:
                    self.assertEqual(len(json.loads(b)["mesh"]["faces"]), 6)
            self.assertGreaterEqual(s.metric('dupin_rejected_requests_total{reason="queue_full"}'), 1)
        finally:
            s.stop()


class Sigterm(unittest.TestCase):
    def test_in_flight_requests_are_answered(self):
        s = Server("--workers", "2", "--queue", "2", "--test-hooks")
        results = []

        def one():
            try:
                results.append(s.request("POST", "/v1/remesh", body(_test_sleep_ms=800), timeout=30)[0])
            except Exception as e:
                results.append(repr(e))

        threads = [threading.Thread(target=one) for _ in range(3)]  # 2 running, 1 queued
        for t in threads:
            t.start()
        s.wait_metric("dupin_in_flight_requests", lambda v: v >= 3)
        t0 = time.time()
        s.proc.send_signal(signal.SIGTERM)
        # While draining: not ready, new work refused.
        time.sleep(0.1)
        st, _, b = s.request("GET", "/readyz")
        self.assertEqual(st, 503)
        self.assertEqual(json.loads(b)["status"], "draining")
        st, _, _ = s.request("POST", "/v1/remesh", body())
        self.assertEqual(st, 503)
        for t in threads:
            t.join(30)
        self.assertEqual(results, [200, 200, 200])
        self.assertEqual(s.proc.wait(20), 0)
        s.stop()
        self.assertLess(time.time() - t0, 10)
        lines = [json.loads(l) for l in s.log if l.startswith("{")]
        self.assertTrue(any(l.get("path") == "/v1/remesh" and l.get("status") == 200 and l.get("faces") == 6 for l in lines))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    SERVER = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
