#!/usr/bin/env python3
"""Loopback load benchmark of dupin-server: requests/s and p50/p99 latency at 1, 2 and
4 concurrent clients for one mesh, and the HTTP layer's overhead against the pipeline alone
(client-observed latency minus queue wait and run_pipeline time, from the Server-Timing header).
Python stdlib only; not a test (numbers depend on the machine).

usage: bench_server.py DUPIN_SERVER DUPIN_CLI [--shape sphere --resolution 64] [--method tpi]
                       [--seconds 10] [--clients 1,2,4] [--workers N]
"""
import argparse
import http.client
import json
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("server")
    ap.add_argument("cli")
    ap.add_argument("--shape", default="sphere")
    ap.add_argument("--resolution", type=int, default=64)  # icosphere k=16: 5,120 triangles
    ap.add_argument("--method", default="tpi")
    ap.add_argument("--params", default="{}", help="extra params as JSON")
    ap.add_argument("--seconds", type=float, default=10)
    ap.add_argument("--clients", default="1,2,4")
    ap.add_argument("--workers", type=int, default=0)
    a = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        obj = f"{tmp}/mesh.obj"
        subprocess.run([a.cli, "generate", a.shape, "--resolution", str(a.resolution), "-o", obj], check=True,
                       capture_output=True)
        mesh = open(obj, "rb").read()
    ntri = sum(1 for line in mesh.splitlines() if line.startswith(b"f "))
    flags = ["--bind", "127.0.0.1", "--port", "0", "--log-format", "none", "--queue", "64"]
    if a.workers:
        flags += ["--workers", str(a.workers)]
    proc = subprocess.Popen([a.server, *flags], stderr=subprocess.PIPE, text=True)
    port = int(re.search(r":(\d+) ", proc.stderr.readline()).group(1))
    params = {"method": a.method}
    params.update(json.loads(a.params))
    query = "&".join(f"{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in params.items())
    path = "/v1/remesh?" + query
    print(f"dupin-server bench: {a.shape} {ntri} triangles, params {params}, {a.seconds:.0f} s per level")
    print(f"{'clients':>7} {'req/s':>8} {'p50 ms':>8} {'p99 ms':>8} {'pipeline ms':>11} {'queue ms':>8} {'http overhead':>13} {'errors':>6}")
    try:
        for n in [int(x) for x in a.clients.split(",")]:
            lat, pipe, queue, errors = [], [], [], [0]
            lock = threading.Lock()
            stop = time.time() + a.seconds

            def client():
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=300)
                while time.time() < stop:
                    t0 = time.perf_counter()
                    c.request("POST", path, body=mesh, headers={"Content-Type": "model/obj"})
                    r = c.getresponse()
                    body = r.read()
                    dt = time.perf_counter() - t0
                    with lock:
                        if r.status != 200:
                            errors[0] += 1
                            continue
                        lat.append(dt)
                        timing = dict(re.findall(r"(\w+);dur=([0-9.]+)", r.getheader("Server-Timing", "")))
                        pipe.append(float(timing.get("pipeline", 0)) / 1e3)
                        queue.append(float(timing.get("queue", 0)) / 1e3)
                c.close()

            t_start = time.time()
            threads = [threading.Thread(target=client) for _ in range(n)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            wall = time.time() - t_start
            if not lat:
                print(f"{n:>7} no successful requests ({errors[0]} errors)")
                continue
            lat.sort()
            p50 = statistics.median(lat) * 1e3
            p99 = lat[min(len(lat) - 1, int(0.99 * len(lat)))] * 1e3
            mean_lat, mean_pipe, mean_queue = statistics.mean(lat), statistics.mean(pipe), statistics.mean(queue)
            overhead = (mean_lat - mean_pipe - mean_queue) / mean_lat * 100
            print(f"{n:>7} {len(lat) / wall:>8.2f} {p50:>8.1f} {p99:>8.1f} {mean_pipe * 1e3:>11.1f} {mean_queue * 1e3:>8.1f} {overhead:>12.1f}% {errors[0]:>6}")
    finally:
        proc.terminate()
        proc.wait(30)


if __name__ == "__main__":
    sys.exit(main())
