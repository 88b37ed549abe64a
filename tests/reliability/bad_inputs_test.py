#!/usr/bin/env python3
"""Bad-input corpus against a real dupin-server: every case of
tests/bad_inputs/make_corpus.py (generated into a temp dir) plus Draco cases made from the server's
own Draco output. Each must answer a 4xx JSON error naming the problem, or a valid 200 result
listing the repair, never 5xx, never hang (client timeout), and /livez must answer after it.

usage: bad_inputs_test.py path/to/dupin-server [only-case-substring]
env: DUPIN_BAD_INPUT_TIMEOUT_S (client timeout per request, default 60)
"""
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from dupin_proc import Server, check_result, error_of  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "..", "bad_inputs"))
from make_corpus import draco_varint  # noqa: E402

CORPUS = os.path.join(HERE, "..", "bad_inputs", "make_corpus.py")
TIMEOUT = float(os.environ.get("DUPIN_BAD_INPUT_TIMEOUT_S", "60"))
MAX_FACES = 2000


def edgebreaker_face_claim(drc, faces):
    """`drc` (edgebreaker, as the server writes it) with its face count replaced: after the 11-byte
    header come the traversal type and the varints num_encoded_vertices and num_faces."""
    def varint_end(pos):
        while drc[pos] & 0x80:
            pos += 1
        return pos + 1
    at = varint_end(12)
    return drc[:at] + draco_varint(faces) + drc[varint_end(at):]


def judge(case, status, headers, body):
    """None when the answer is acceptable, else what is wrong."""
    kw = [k.lower() for k in case["keywords"]]
    expect = case["expect"]
    if expect == "hops_error":
        if status != 200:
            return "Hops answer with HTTP %d" % status
        j = json.loads(body)
        errs = " ".join(j.get("errors") or []).lower()
        if not errs:
            return "Hops answer without errors"
        if headers.get("x-dupin-status", "").startswith("5"):
            return "Hops error with X-Dupin-Status %s: %s" % (headers.get("x-dupin-status"), errs[:200])
        if kw and not any(k in errs for k in kw):
            return "Hops error does not name the problem %s: %s" % (kw, errs[:300])
        return None
    if 400 <= status < 500:
        if status == 499:
            return "499 (cancelled) for a bad input"
        try:
            e = error_of(body)
        except AssertionError as x:
            return str(x)
        text = (e["message"] + " " + str(e.get("field", ""))).lower()
        if kw and not any(k in text for k in kw):
            return "%d error does not name the problem (want one of %s): %s [%s]" % (status, kw, e["message"][:300],
                                                                                       e.get("field"))
        if expect == "ok":
            return "want 200, got %d: %s" % (status, e["message"][:300])
        return None
    if status == 200:
        if expect == "4xx":
            return "want 4xx, got 200"
        try:
            j = check_result(body)
        except (AssertionError, ValueError, KeyError) as x:
            return "200 but not a valid result: %s" % x
        if expect == "4xx_or_repair":
            kinds = [r["kind"] for r in j.get("validation", {}).get("repairs", [])]
            if not any(k in kinds for k in case["repairs"]):
                return "200 without the repair listed (want one of %s, got %s)" % (case["repairs"], kinds)
        return None
    msg = body[:300].decode(errors="replace")
    return "status %d: %s" % (status, msg)


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    binary = sys.argv[1]
    only = sys.argv[2] if len(sys.argv) > 2 else ""
    tmp = tempfile.mkdtemp(prefix="dupin-bad-inputs-")
    subprocess.run([sys.executable, CORPUS, tmp], check=True)
    cases = json.load(open(os.path.join(tmp, "cases.json")))
    s = Server(binary, "--workers", "2", "--queue", "4", "--max-faces", str(MAX_FACES), "--timeout-s", str(TIMEOUT),
               "--max-decompressed-mb", "32")
    failures = []
    t_all = time.time()
    try:
        # Draco cases from the server's own output (a valid .drc, then broken copies).
        grid_obj = open(os.path.join(tmp, "flat_grid_tpi.body"), "rb").read()
        st, _, drc = s.request("POST", "/v1/remesh?method=tpi", grid_obj,
                               {"Content-Type": "model/obj", "Accept": "application/octet-stream"}, timeout=TIMEOUT)
        if st == 200 and drc.startswith(b"DRACO"):
            kw = ["draco", "decode", "truncat"]
            # decodable but scrambled data may also fail validation, which must name the element
            kw_any = kw + ["vertices[", "faces[", "manifold"]
            for name, data, expect in (("draco_valid", drc, "ok"), ("draco_truncated_half", drc[: len(drc) // 2], "4xx"),
                                       ("draco_truncated_header", drc[:12], "4xx"),
                                       ("draco_bitflip_header", drc[:8] + bytes([drc[8] ^ 0xFF]) + drc[9:], "4xx_or_ok"),
                                       ("draco_zeroed_tail", drc[: len(drc) // 3] + b"\0" * (len(drc) - len(drc) // 3),
                                        "4xx_or_ok"),
                                       ("draco_1200M_face_claim", edgebreaker_face_claim(drc, 1_200_000_000), "4xx")):
                with open(os.path.join(tmp, name + ".body"), "wb") as f:
                    f.write(data)
                cases.append({"name": name, "file": name + ".body", "path": "/v1/remesh", "query": "method=tpi",
                              "content_type": "application/octet-stream", "headers": {}, "expect": expect,
                              "keywords": kw if expect == "4xx" else kw_any, "repairs": []})
        else:
            failures.append(("draco_from_server", "could not get a Draco answer: %d %r" % (st, drc[:200])))

        for case in cases:
            if only and only not in case["name"]:
                continue
            data = open(os.path.join(tmp, case["file"]), "rb").read()
            headers = dict(case["headers"])
            if case["content_type"]:
                headers["Content-Type"] = case["content_type"]
            path = case["path"] + ("?" + case["query"] if case["query"] else "")
            t0 = time.time()
            try:
                st, h, b = s.request("POST", path, data, headers, timeout=TIMEOUT)
                problem = judge(case, st, h, b)
            except Exception as e:  # timeout, reset, ...: a hang or a crash
                st, problem = -1, "no answer: %r" % e
            dt = time.time() - t0
            if not s.alive():
                problem = (problem or "") + " / SERVER DIED (exit %s)" % s.proc.returncode
            print("%-40s %4d %6.2fs %s" % (case["name"], st, dt, problem or "ok"), flush=True)
            if problem:
                failures.append((case["name"], problem))
            if not s.alive():
                s = Server(binary, "--workers", "2", "--queue", "4", "--max-faces", str(MAX_FACES),
                           "--timeout-s", str(TIMEOUT), "--max-decompressed-mb", "32")
                continue
            try:
                lst, _, _ = s.request("GET", "/livez", timeout=10)
                if lst != 200:
                    failures.append((case["name"], "/livez answered %d afterwards" % lst))
            except Exception as e:
                failures.append((case["name"], "/livez failed afterwards: %r" % e))
    finally:
        s.stop()
    print("%d cases in %.1f s, %d failures" % (len(cases), time.time() - t_all, len(failures)))
    for name, p in failures:
        print("FAIL %s: %s" % (name, p))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
