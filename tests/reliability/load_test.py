#!/usr/bin/env python3
"""Load and soak test for dupin-server, loopback only and bounded: 4x more concurrent
clients than workers for a fixed time. Passes when there are no errors other than 503 (busy),
every accepted request is answered with exactly the reference result (the pipeline is
deterministic), and resident memory after the run is within 10 % of its level after warm-up.
Prints throughput, p50/p99 latency of accepted requests and the memory figures.

usage: load_test.py path/to/dupin-server [--default-seconds N]
env: DUPIN_LOAD_SECONDS or DUPIN_CI_LOAD_SECONDS (measured run; default --default-seconds, else 60), DUPIN_LOAD_WARMUP_SECONDS (default 10),
     DUPIN_LOAD_WORKERS (default 2), DUPIN_LOAD_CLIENTS (default 4 x workers),
     DUPIN_LOAD_MEM_TOLERANCE (default 0.10)
"""
import json
import os
import random
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "bad_inputs"))
from dupin_proc import Server, check_result  # noqa: E402
import make_corpus as mc  # noqa: E402

SECONDS = 60.0  # set in main(): DUPIN_LOAD_SECONDS, else DUPIN_CI_LOAD_SECONDS, else --default-seconds, else 60
WARMUP = float(os.environ.get("DUPIN_LOAD_WARMUP_SECONDS", "10"))
WORKERS = int(os.environ.get("DUPIN_LOAD_WORKERS", "2"))
CLIENTS = int(os.environ.get("DUPIN_LOAD_CLIENTS", str(4 * WORKERS)))
MEM_TOL = float(os.environ.get("DUPIN_LOAD_MEM_TOLERANCE", "0.10"))


def requests():
    """(name, path, body, headers) of the mixed workload: small TPI and Dupin jobs, JSON and OBJ."""
    sV, sF = mc.icosphere(2)
    gV, gF = mc.grid(10, 10, z=lambda x, y: 0.2 * (x - 0.5) ** 2 - 0.1 * (y - 0.5) ** 2)
    return [
        ("tpi_sphere_json", "/v1/remesh", mc.jmesh(sV, sF, {"method": "tpi"}), {"Content-Type": "application/json"}),
        ("dupin_saddle_obj", "/v1/remesh?method=dupin&target_faces=40", mc.obj(gV, gF), {"Content-Type": "model/obj"}),
        ("tpi_saddle_obj", "/v1/remesh?method=tpi", mc.obj(gV, gF), {"Content-Type": "model/obj"}),
    ]


def signature(j):
    return json.dumps(j["mesh"], sort_keys=True)


def main():
    global SECONDS
    binary = sys.argv[1]
    default = sys.argv[sys.argv.index("--default-seconds") + 1] if "--default-seconds" in sys.argv else "60"
    SECONDS = float(os.environ.get("DUPIN_LOAD_SECONDS") or os.environ.get("DUPIN_CI_LOAD_SECONDS") or default)
    s = Server(binary, "--workers", str(WORKERS), "--queue", str(WORKERS), "--timeout-s", "120",
               "--log-format", "none")
    reqs = requests()
    ref = {}
    for name, path, body, headers in reqs:  # reference answers, one at a time
        st, _, b = s.request("POST", path, body, headers, timeout=120)
        assert st == 200, (name, st, b[:300])
        ref[name] = signature(check_result(b))
    lock = threading.Lock()
    stats = {"ok": 0, "busy": 0, "errors": [], "lat": []}
    phase = {"measure": False, "stop": False}

    def client(k):
        rnd = random.Random(k)
        while not phase["stop"]:
            name, path, body, headers = reqs[rnd.randrange(len(reqs))]
            t0 = time.time()
            try:
                st, _, b = s.request("POST", path, body, headers, timeout=120)
            except Exception as e:
                with lock:
                    stats["errors"].append("%s: no answer: %r" % (name, e))
                continue
            dt = time.time() - t0
            problem = None
            if st == 200:
                try:
                    if signature(check_result(b)) != ref[name]:
                        problem = "%s: answer differs from the reference" % name
                except Exception as e:
                    problem = "%s: bad 200 answer: %r" % (name, e)
            elif st != 503:
                problem = "%s: status %d: %s" % (name, st, b[:200])
            with lock:
                if phase["measure"]:
                    if problem:
                        stats["errors"].append(problem)
                    elif st == 200:
                        stats["ok"] += 1
                        stats["lat"].append(dt)
                    else:
                        stats["busy"] += 1
                elif problem:
                    stats["errors"].append("warm-up: " + problem)
            if st == 503:
                time.sleep(rnd.uniform(0.02, 0.1))  # a polite client backs off a little

    threads = [threading.Thread(target=client, args=(k,), daemon=True) for k in range(CLIENTS)]
    for t in threads:
        t.start()
    time.sleep(WARMUP)
    rss_warm = s.rss_kb()
    with lock:
        phase["measure"] = True
    t_start = time.time()
    peak = rss_warm
    while time.time() - t_start < SECONDS:
        time.sleep(min(1.0, SECONDS))
        peak = max(peak, s.rss_kb())
    phase["stop"] = True
    for t in threads:
        t.join(150)
    elapsed = time.time() - t_start
    time.sleep(0.5)
    rss_end = s.rss_kb()
    busy_workers = s.metric("dupin_workers_busy")
    rc = s.stop()
    lat = sorted(stats["lat"])

    def pct(p):
        return lat[min(len(lat) - 1, int(p * len(lat)))] if lat else float("nan")

    drift = (rss_end - rss_warm) / rss_warm if rss_warm > 0 else float("nan")
    print("load: %d workers, %d clients, %.0f s: %d accepted (%.1f/s), %d busy (503), %d errors" %
          (WORKERS, CLIENTS, elapsed, stats["ok"], stats["ok"] / elapsed, stats["busy"], len(stats["errors"])))
    print("latency of accepted requests: p50 %.3f s, p99 %.3f s, max %.3f s" % (pct(0.5), pct(0.99), lat[-1] if lat else 0))
    print("RSS: %.1f MB after warm-up, %.1f MB peak, %.1f MB after the run (drift %+.1f %%)" %
          (rss_warm / 1024, peak / 1024, rss_end / 1024, 100 * drift))
    failures = list(stats["errors"][:20])
    if stats["ok"] == 0:
        failures.append("no request was accepted")
    if stats["busy"] == 0:
        print("note: no 503 seen (the queue absorbed every client)")
    if abs(drift) > MEM_TOL and rss_end > rss_warm:
        failures.append("resident memory grew %.1f %% (> %.0f %%)" % (100 * drift, 100 * MEM_TOL))
    if busy_workers not in (0, -1):
        failures.append("%s workers still busy after the run" % busy_workers)
    if rc != 0:
        failures.append("dupin-server exited with %s after SIGTERM" % rc)
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
