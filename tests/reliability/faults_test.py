#!/usr/bin/env python3
"""Fault tests for dupin-server, on the real binary with --test-hooks:
- an exception injected into a pipeline stage (_test_fail_stage) → 500 with an error id that is in
  the log, and the worker survives (the next request is answered, no worker stays busy);
- a deadline on a real pipeline run → 504, and the worker is free again within a bounded time
  (the stages honour the cancel token);
- client disconnect mid-request → the job is cancelled (dupin_cancelled_jobs_total{reason=
  "disconnect"}) and the worker is freed;
- SIGTERM under load → every accepted in-flight request is answered, the process exits 0;
- 60 slow clients sending their headers a byte at a time → /livez and a remesh are still answered.

usage: faults_test.py path/to/dupin-server [unittest args]
env: DUPIN_FAULT_FREE_S (bound for a cancelled worker to be free again, default 10)
"""
import json
import os
import signal
import socket
import sys
import threading
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "bad_inputs"))
from dupin_proc import Server, check_result, error_of  # noqa: E402
import make_corpus as mc  # noqa: E402

SERVER = None
FREE_S = float(os.environ.get("DUPIN_FAULT_FREE_S", "10"))
SMALL = mc.icosphere(1)
BIG = mc.icosphere(5)  # 20480 triangles: the Dupin pipeline takes well over a second on it
JSON = {"Content-Type": "application/json"}


def body(mesh, **params):
    return json.dumps({"mesh": {"vertices": mesh[0], "faces": mesh[1]}, "params": params})


class Faults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Server(SERVER, "--workers", "2", "--queue", "2", "--test-hooks", "--timeout-s", "120")

    @classmethod
    def tearDownClass(cls):
        cls.s.stop()

    def assert_workers_free(self, bound=FREE_S):
        t0 = time.time()
        v = self.s.wait_metric("dupin_workers_busy", lambda v: v == 0, timeout=bound)
        self.assertEqual(v, 0, "a worker is still busy %.1f s later" % (time.time() - t0))
        return time.time() - t0

    def test_exception_in_stage_is_500_with_id_and_worker_survives(self):
        for method, stage in (("dupin", "validate"), ("dupin", "curvature"), ("dupin", "field"), ("dupin", "param"),
                              ("dupin", "extract"), ("dupin", "planarize"), ("tpi", "tpi"), ("dupin", "measure")):
            with self.subTest(stage=stage):
                p = {"method": method, "_test_fail_stage": stage}
                if method == "dupin":
                    p["target_faces"] = 30
                st, _, b = self.s.request("POST", "/v1/remesh", body(SMALL, **p), JSON)
                self.assertEqual(st, 500, b[:300])
                e = error_of(b)
                self.assertEqual(e["code"], "internal")
                self.assertIn("id ", e["message"])
                err_id = e["message"].split("id ")[-1].rstrip(")")
                self.assertNotIn("injected", e["message"])  # the detail stays in the log
                # the log line is written by the server's thread: on a loaded machine it may
                # come a little after the answer
                logged = []
                for _ in range(100):
                    logged = [l for l in self.s.log if err_id in l and "injected into stage " + stage in l]
                    if logged:
                        break
                    time.sleep(0.05)
                self.assertTrue(logged, "error id %s not logged with the detail" % err_id)
                st, _, b = self.s.request("POST", "/v1/remesh", body(SMALL, method="tpi"), JSON)
                self.assertEqual(st, 200, b[:300])
                check_result(b)
                self.assert_workers_free(2)
        # a raw OBJ body goes the same way
        st, h, b = self.s.request("POST", "/v1/remesh?method=tpi&_test_fail_stage=tpi", mc.obj(*SMALL),
                                  {"Content-Type": "model/obj"})
        self.assertEqual(st, 500)

    def test_deadline_is_504_and_frees_the_worker(self):
        t0 = time.time()
        st, _, b = self.s.request("POST", "/v1/remesh", body(BIG, method="dupin", timeout_s=0.5), JSON, timeout=60)
        dt = time.time() - t0
        self.assertEqual(st, 504, b[:300])
        self.assertEqual(error_of(b)["code"], "timeout")
        self.assertLess(dt, 5, "the 504 came %.1f s after a 0.5 s deadline" % dt)
        free = self.assert_workers_free()
        print("\ndeadline: 504 after %.2f s, worker free %.2f s later" % (dt, free), file=sys.stderr)
        st, _, b = self.s.request("POST", "/v1/remesh", body(SMALL, method="tpi"), JSON)
        self.assertEqual(st, 200)

    def test_client_disconnect_cancels_the_job(self):
        series = 'dupin_cancelled_jobs_total{reason="disconnect"}'
        before = max(0.0, self.s.metric(series))
        data = body(BIG, method="dupin").encode()
        sock = socket.create_connection(("127.0.0.1", self.s.port))
        sock.sendall(b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     b"Content-Length: %d\r\n\r\n" % len(data) + data)
        self.assertGreaterEqual(self.s.wait_metric("dupin_workers_busy", lambda v: v >= 1), 1)
        time.sleep(0.3)  # inside the pipeline by now
        sock.close()
        t0 = time.time()
        self.assertGreaterEqual(self.s.wait_metric(series, lambda v: v >= before + 1), before + 1)
        free = self.assert_workers_free()
        print("\ndisconnect: cancelled, worker free %.2f s after the close" % (time.time() - t0), file=sys.stderr)
        self.assertLess(free, FREE_S)


class SlowClients(unittest.TestCase):
    """Slowloris: 60 connections dribbling their headers a byte at a time (more than the 16
    connection threads --workers 2 --queue 2 gives) must not starve /livez or real requests."""

    def test_byte_at_a_time_headers_do_not_starve_livez(self):
        s = Server(SERVER, "--workers", "2", "--queue", "2")
        stop = threading.Event()
        socks = []
        try:
            for _ in range(60):
                socks.append(socket.create_connection(("127.0.0.1", s.port), timeout=5))
            head = b"POST /v1/remesh HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nX-Pad: " + b"a" * 400

            def dribble():
                k = 0
                while not stop.is_set() and k < len(head):
                    for c in socks:
                        try:
                            c.send(head[k:k + 1])
                        except OSError:
                            pass
                    k += 1
                    stop.wait(0.25)

            t = threading.Thread(target=dribble, daemon=True)
            t.start()
            time.sleep(1.0)  # every slow connection has a thread by now
            worst = 0.0
            for _ in range(5):
                t0 = time.time()
                st, _, b = s.request("GET", "/livez", timeout=5)
                worst = max(worst, time.time() - t0)
                self.assertEqual(st, 200, b[:200])
                time.sleep(0.5)
            st, _, b = s.request("POST", "/v1/remesh", body(SMALL, method="tpi"), JSON, timeout=30)
            self.assertEqual(st, 200, b[:300])
            self.assertTrue(t.is_alive(), "the slow connections finished their headers too early")
            print("\nslowloris: 60 slow connections, /livez answered in <= %.2f s" % worst, file=sys.stderr)
        finally:
            stop.set()
            for c in socks:
                c.close()
            s.stop()


class Sigterm(unittest.TestCase):
    def test_in_flight_requests_finish(self):
        s = Server(SERVER, "--workers", "2", "--queue", "4", "--test-hooks")
        results = []
        lock = threading.Lock()

        def one(k):
            try:
                p = {"method": "tpi" if k % 2 else "dupin", "target_faces": 30, "_test_sleep_ms": 1500}
                st, _, b = s.request("POST", "/v1/remesh", body(SMALL, **p), JSON, timeout=60)
                ok = st != 200 or bool(check_result(b))
            except Exception as e:
                st, ok, b = -1, False, repr(e).encode()
            with lock:
                results.append((st, ok, b[:200]))

        threads = [threading.Thread(target=one, args=(k,)) for k in range(6)]
        try:
            for t in threads:
                t.start()
            busy = s.wait_metric("dupin_workers_busy", lambda v: v >= 2)
            # all six accepted (2 running, 4 queued) before the signal: those must all be answered
            in_flight = s.wait_metric("dupin_in_flight_requests", lambda v: v >= 6)
            s.proc.send_signal(signal.SIGTERM)
            time.sleep(0.1)
            try:  # new work after SIGTERM: 503, or refused once the listener is closed
                late, _, _ = s.request("POST", "/v1/remesh", body(SMALL, method="tpi"), JSON, timeout=30)
            except ConnectionError:
                late = "refused"
            for t in threads:
                t.join(60)
            rc = s.proc.wait(60)
        finally:
            s.stop()
        self.assertGreaterEqual(busy, 2, results)
        self.assertGreaterEqual(in_flight, 6, results)
        self.assertIn(late, (503, "refused"))
        self.assertEqual(rc, 0)
        self.assertEqual(len(results), 6)
        statuses = [r[0] for r in results]
        self.assertNotIn(-1, statuses, results)  # nothing lost or reset
        self.assertEqual(statuses.count(200), 6, results)  # running and queued ones finished
        for st, ok, b in results:
            self.assertTrue(ok, b)


if __name__ == "__main__":
    SERVER = sys.argv.pop(1)
    unittest.main(verbosity=2)
