"""dupin_client (clients/python) against a real dupin-server started here: remesh from lists and
from OBJ, OBJ output, typed options from /v1/info, errors, gzip bodies, retry on 503 with
Retry-After, timeouts, the progress stream and the command line."""
import json
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

from dupin_test_server import run_cli, REPO, TestServer, height_field

import dupin_client
from dupin_client import Client, DupinError, Options, read_obj, write_obj
from dupin_client.obj import obj_text

CLIENT_DIR = os.path.join(REPO, "clients", "python")


def check_mesh(test, result):
    """Every face index is a valid vertex, faces have >= 3 distinct vertices, per-face arrays match."""
    nv = len(result.vertices)
    test.assertGreater(nv, 0)
    test.assertGreater(len(result.faces), 0)
    for f in result.faces:
        test.assertGreaterEqual(len(f), 3)
        test.assertEqual(len(set(f)), len(f))
        for i in f:
            test.assertTrue(0 <= i < nv, "face index {} out of range".format(i))
    test.assertEqual(len(result.planarity), len(result.faces))
    test.assertEqual(len(result.face_types), len(result.faces))


class RemeshTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = TestServer(workers=2, queue=8).__enter__()
        cls.client = Client(cls.server.url, timeout=120, retries=2)
        cls.tmp = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        cls.tmp.cleanup()

    def test_health_and_info(self):
        self.assertEqual(self.client.health(), {"live": True, "ready": True})
        info = self.client.info()
        cls = self.client.options_class()
        names = set(cls.specs)
        for documented in ("method", "hex_size", "target_faces", "a", "lambda", "reshape", "planarity_target"):
            self.assertIn(documented, names)
        # The static dataclass knows every parameter the server has (a new one must be added there).
        static = set(Options().to_params().keys()) | {f.metadata.get("name", f.name) for f in Options.__dataclass_fields__.values()}
        self.assertEqual(names - static, set(), "server parameters missing from dupin_client.Options")
        self.assertIn("tpi", cls.specs["method"]["choices"])
        opt = cls(method="tpi", hex_size=2.0)
        self.assertEqual(opt.validate().to_params(), {"method": "tpi", "hex_size": 2.0})
        with self.assertRaises(DupinError) as e:
            cls(a=1000.0).validate()
        self.assertEqual(e.exception.field, "params.a")
        with self.assertRaises(DupinError) as e:  # [0, 0.9): the server excludes the bound, so does the client
            cls(delta_min=0.9).validate()
        self.assertEqual(e.exception.field, "params.delta_min")
        cls(delta_min=0.85).validate()
        self.assertIsInstance(info, dict)

    def test_remesh_lists_tpi(self):
        v, f = height_field(10, kind="saddle")
        r = self.client.remesh(v, f, method="tpi")
        check_mesh(self, r)
        # Tangent-plane intersection: one dual face per input vertex away from the boundary; the
        # interior vertices of a regular grid have valence 6, so almost all faces are hexagons.
        hexes = sum(1 for face in r.faces if len(face) == 6)
        self.assertGreaterEqual(hexes, 0.5 * len(r.faces))
        self.assertLessEqual(len(r.faces), len(v))
        self.assertIn("total", r.times)
        self.assertIsInstance(r.statistics, dict)
        self.assertIsInstance(r.warnings, list)

    def test_remesh_default_method(self):
        # The paper's full pipeline (method "dupin", the default) through the client.
        v, f = height_field(12, kind="dome")
        r = self.client.remesh(v, f, planarity_target=1.0)
        check_mesh(self, r)
        self.assertEqual(r.raw.get("warnings"), r.warnings)
        hexes = sum(1 for t in r.face_types if t.startswith("hex_"))
        self.assertGreater(hexes, 0, r.face_type_counts())
        # One rule: the per-face types, counted, are the structure's counts (zeros left out).
        structure = r.statistics["structure"]
        self.assertEqual(r.face_type_counts(), {t: n for t, n in structure["face_types"].items() if n})
        self.assertGreater(structure["face_types"]["boundary_cell"], 0)  # an open height field
        self.assertEqual(structure["concave_hex"], structure["face_types"]["hex_concave"])
        for p in r.planarity:
            self.assertTrue(0 <= p < 100, p)
        self.assertIn("structure", r.statistics)
        # Every face's distance to the input; the farthest is the one-sided Hausdorff distance.
        self.assertEqual(len(r.distance), r.num_faces)
        self.assertAlmostEqual(max(r.distance), r.statistics["distance"]["max_out_to_in"], places=9)

    def test_feature_curves_of_a_roof(self):
        # The ridge of a gable roof (a 53 degree crease): one polyline along y = 0, z = 2.5, model units.
        v, f = height_field(12, kind="roof")
        r = self.client.remesh(v, f, feature_angle=30, stop_after="extract")
        self.assertGreaterEqual(len(r.feature_curves), 1, r.statistics.get("features"))
        length = 0.0
        for c in r.feature_curves:
            for p in c:
                self.assertAlmostEqual(p[1], 0.0, places=9)
                self.assertAlmostEqual(p[2], 2.5, places=9)
            length += sum(math.dist(a, b) for a, b in zip(c, c[1:]))
        self.assertAlmostEqual(length, 10.0, places=9)
        # Below the feature angle, and on a smooth dome: none.
        self.assertEqual(self.client.remesh(v, f, feature_angle=60, stop_after="extract").feature_curves, [])
        dv, df = height_field(8, kind="dome")
        self.assertEqual(self.client.remesh(dv, df, stop_after="extract").feature_curves, [])

    def test_remesh_with_options_object(self):
        v, f = height_field(8, kind="dome")
        r1 = self.client.remesh(v, f, Options(method="tpi"))
        r2 = self.client.remesh(v, f, method="tpi")
        self.assertEqual(r1.faces, r2.faces)  # deterministic by default

    def test_variants_list_each_layout_with_its_seed(self):
        v, f = height_field(10, kind="roof")  # two planar halves: nothing guides the rows
        r = self.client.remesh(v, f, Options(variants=2, variant_seed=3))
        self.assertEqual([x.seed for x in r.variants], [3, 4])
        self.assertEqual(r.variants[0].faces, r.faces)
        for x in r.variants:
            check_mesh(self, x)
            self.assertEqual(x.flatness["faces_above_tolerance"], 0)
        self.assertNotEqual(r.variants[1].vertices, r.variants[0].vertices)
        self.assertEqual(self.client.remesh(v, f, method="tpi").variants, [])

    def test_remesh_obj_json_and_obj(self):
        v, f = height_field(9, kind="dome")
        path = os.path.join(self.tmp.name, "dome.obj")
        write_obj(v, path, faces=f)
        r = self.client.remesh_obj(path, method="tpi")
        check_mesh(self, r)
        text = self.client.remesh_obj(path, method="tpi", accept="obj")
        ov, of = read_obj(text, is_text=True)
        self.assertEqual(len(of), len(r.faces))
        self.assertEqual(len(ov), len(r.vertices))
        out = os.path.join(self.tmp.name, "dome_phex.obj")
        r.write_obj(out)
        bv, bf = read_obj(out)
        self.assertEqual(bf, r.faces)
        for a, b in zip(bv, r.vertices):
            for x, y in zip(a, b):
                self.assertAlmostEqual(x, y, places=12)

    def test_gzip_request_body(self):
        v, f = height_field(10, kind="saddle")
        gz = Client(self.server.url, timeout=120, gzip_min_bytes=1)
        plain = Client(self.server.url, timeout=120, gzip_min_bytes=None)
        self.assertEqual(gz.remesh(v, f, method="tpi").faces, plain.remesh(v, f, method="tpi").faces)

    def test_errors_carry_code_field_status(self):
        v, f = height_field(4)
        with self.assertRaises(DupinError) as e:
            self.client.remesh(v, f, method="tpi", a=-3)
        self.assertEqual(e.exception.status, 400)
        self.assertEqual(e.exception.code, "invalid_input")
        self.assertEqual(e.exception.field, "params.a")
        with self.assertRaises(DupinError) as e:
            self.client.remesh(v, f, no_such_param=1)
        self.assertEqual(e.exception.field, "params.no_such_param")
        with self.assertRaises(DupinError) as e:
            self.client.remesh(v, f + [[0, 1, 999]], method="tpi")
        self.assertIn(e.exception.status, (400, 422))
        self.assertTrue(e.exception.field and "faces" in e.exception.field, e.exception.field)
        self.assertIn("999", e.exception.message)
        with self.assertRaises(DupinError) as e:
            self.client.request("POST", "/v1/remesh", body="not json", content_type="application/json")
        self.assertEqual(e.exception.status, 400)
        with self.assertRaises(DupinError) as e:
            self.client.request("POST", "/v1/remesh", body="x", content_type="image/png")
        self.assertEqual(e.exception.status, 415)

    def test_connection_refused_is_a_dupin_error(self):
        c = Client("http://127.0.0.1:9", timeout=2, retries=2, backoff=0.01)
        c.sleep = lambda s: None
        with self.assertRaises(DupinError) as e:
            c.info()
        self.assertEqual(e.exception.code, "connection")
        self.assertEqual(c.last_attempts, 3)

    def test_cli(self):
        v, f = height_field(8, kind="saddle")
        src = os.path.join(self.tmp.name, "cli_in.obj")
        dst = os.path.join(self.tmp.name, "cli_out.obj")
        rep = os.path.join(self.tmp.name, "cli_report.json")
        write_obj(v, src, faces=f)
        run = lambda *a: run_cli(self.server.url, *a)
        p = run("remesh", src, "-o", dst, "--method", "tpi", "--report", rep)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("faces", p.stdout)
        ov, of = read_obj(dst)
        with open(rep) as fh:
            report = json.load(fh)
        self.assertEqual(len(of), len(report["faces"]))
        self.assertNotIn("mesh", report)
        # The flatness options reach the server typed, and the summary reports against them.
        p = run("remesh", src, "--planarity-tolerance", "1e-5", "--exact-planes", "true", "--report", rep)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(rep) as fh:
            flat = json.load(fh)["statistics"]["flatness"]
        self.assertEqual(flat["tolerance"], 1e-5)
        self.assertGreater(flat["exact_vertices"], 0)
        self.assertIn("tolerance 1e-05 model units; {} of ".format(flat["faces_above_tolerance"]), p.stdout)
        self.assertIn("max plane distance {:.3g} model units ".format(flat["max"]), p.stdout)
        for line in p.stdout.splitlines():
            if "distance" in line:
                self.assertRegex(line, r"model units|of its face's diameter|% of", line)
        p = run("remesh", src, "--method", "tpi", "--a", "-1")
        self.assertEqual(p.returncode, 3)
        self.assertIn("params.a", p.stderr)
        p = run("health")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(json.loads(p.stdout)["ready"])
        p = run("info")
        self.assertEqual(p.returncode, 0, p.stderr)
        json.loads(p.stdout)

    def test_cli_server_after_the_subcommand_and_hex_size_refusal(self):
        # The usage the module's docstring gives: --server after "remesh".
        v, f = height_field(8, size=2.0, kind="saddle")
        src = os.path.join(self.tmp.name, "cli_after.obj")
        write_obj(v, src, faces=f)
        env = dict(os.environ, PYTHONPATH=CLIENT_DIR, DUPIN_SERVER="http://127.0.0.1:9")  # nobody there
        run = lambda *a: subprocess.run([sys.executable, "-m", "dupin_client"] + list(a),
                                        env=env, capture_output=True, text=True, timeout=120)
        p = run("remesh", src, "--method", "tpi", "--server", self.server.url)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("faces", p.stdout)
        p = run("health", "--server", self.server.url)
        self.assertEqual(p.returncode, 0, p.stderr)
        # A hex size that is most of the model (2 x 2 units) is refused before anything is sent,
        # naming a size that fits; --force sends it anyway.
        p = run("remesh", src, "--hex-size", "1.5", "--server", self.server.url)
        self.assertEqual(p.returncode, 2, p.stdout)
        self.assertIn("hex_size 1.5 is", p.stderr)
        self.assertIn("--force", p.stderr)
        p = run("remesh", src, "--hex-size", "1.5", "--force", "--server", self.server.url)
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run("remesh", src, "--hex-size", "0.2", "--server", self.server.url)
        self.assertEqual(p.returncode, 0, p.stderr)


def _readyz(url):
    """/readyz's JSON whatever its status (503 while the queue is full)."""
    try:
        with urllib.request.urlopen(url + "/readyz", timeout=5) as r:
            return json.loads(r.read())
    except urllib.error.HTTPError as e:
        return json.loads(e.read() or b"{}")


class BusyServerTest(unittest.TestCase):
    """One worker, no queue, test hooks on: a held request makes the next one 503."""

    @classmethod
    def setUpClass(cls):
        cls.server = TestServer(workers=1, queue=0, test_hooks=1, retry_after_s=1).__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)

    def _hold(self, ms):
        v, f = height_field(4)
        out = {}

        def run():
            try:
                c = Client(self.server.url, timeout=60, retries=20, backoff=0.02, max_backoff=0.05)
                out["result"] = c.remesh(v, f, method="tpi", _test_sleep_ms=ms)
            except DupinError as e:
                out["error"] = e
        self._wait_idle()
        t = threading.Thread(target=run)
        t.start()
        deadline = time.time() + 5
        while time.time() < deadline:  # until the held request has the only worker
            j = _readyz(self.server.url)
            if j.get("workers_busy", 0) >= 1:
                return t, out
            time.sleep(0.02)
        t.join()
        self.fail("the held request never took the worker")

    def _wait_idle(self):
        # The previous test's request must be gone first: the worker is freed a little after its
        # answer is sent (much later under the sanitizers).
        deadline = time.time() + 5
        while time.time() < deadline and _readyz(self.server.url).get("workers_busy", 0) > 0:
            time.sleep(0.02)

    def test_503_without_retry(self):
        t, out = self._hold(1500)
        v, f = height_field(4)
        try:
            with self.assertRaises(DupinError) as e:
                Client(self.server.url, timeout=30, retries=0).remesh(v, f, method="tpi")
            self.assertEqual(e.exception.status, 503)
            self.assertEqual(e.exception.code, "busy")
        finally:
            t.join()
        self.assertIn("result", out, out.get("error"))

    def test_retry_honours_retry_after(self):
        t, out = self._hold(1500)
        v, f = height_field(4)
        c = Client(self.server.url, timeout=30, retries=6, backoff=0.05, max_backoff=5)
        waits = []

        def sleep(s):
            waits.append(s)
            time.sleep(s)
        c.sleep = sleep
        try:
            r = c.remesh(v, f, method="tpi")
        finally:
            t.join()
        check_mesh(self, r)
        self.assertGreaterEqual(c.last_attempts, 2)
        # The server said Retry-After: 1; backoff alone would have waited 0.025..0.05 s.
        self.assertGreaterEqual(waits[0], 1.0)

    def test_timeout(self):
        v, f = height_field(4)
        self._wait_idle()
        c = Client(self.server.url, timeout=0.5, retries=0)
        with self.assertRaises(DupinError) as e:
            c.remesh(v, f, method="tpi", _test_sleep_ms=2000)
        self.assertEqual(e.exception.code, "timeout")
        time.sleep(2.0)  # let the held worker finish before the next test


class ProgressTest(unittest.TestCase):
    """remesh(progress=callback) reads the server's progress stream; the CLI draws it on stderr."""

    @classmethod
    def setUpClass(cls):
        cls.server = TestServer(workers=1, queue=4, test_hooks=1, retry_after_s=1).__enter__()
        cls.tmp = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        cls.tmp.cleanup()

    def test_progress_callback_hears_every_stage_then_the_same_result(self):
        v, f = height_field(30, kind="dome")  # 1800 triangles: fractions inside the long stages
        c = Client(self.server.url, timeout=120, retries=0)
        events = []
        streamed = c.remesh(v, f, progress=events.append)
        plain = c.remesh(v, f)
        self.assertEqual(streamed.faces, plain.faces)
        self.assertEqual(streamed.vertices, plain.vertices)
        self.assertNotIn("event", streamed.raw)
        starts = [e["stage"] for e in events if e["event"] == "stage" and e["status"] == "start"]
        self.assertEqual(starts, ["validate", "features", "curvature", "metric", "curvature_shape", "field", "param", "extract",
                                  "reshape", "planarize", "measure"])
        last = {}
        for e in events:
            if e["event"] == "progress":
                self.assertTrue(0 < e["fraction"] < 1, e)
                self.assertGreaterEqual(e["fraction"], last.get(e["stage"], 0))
                last[e["stage"]] = e["fraction"]
        self.assertIn("planarize", last)

    def test_an_error_on_the_stream_is_raised(self):
        v, f = height_field(8)
        c = Client(self.server.url, timeout=60, retries=0)
        events = []
        with self.assertRaises(DupinError) as e:
            c.remesh(v, f, progress=events.append, _test_fail_stage="param")
        self.assertEqual(e.exception.status, 500)
        self.assertEqual(e.exception.code, "internal")
        self.assertEqual(events[-1], {"event": "stage", "stage": "param", "status": "start"})
        with self.assertRaises(DupinError) as e:  # before the job: a plain 400, raised as before
            c.remesh(v, f, progress=events.append, a=-1)
        self.assertEqual((e.exception.status, e.exception.field), (400, "params.a"))

    def test_retry_waits_reach_the_callback(self):
        v, f = height_field(4)
        hold = threading.Thread(target=lambda: Client(self.server.url, timeout=60, retries=0).remesh(
            v, f, method="tpi", _test_sleep_ms=1500))
        hold.start()
        deadline = time.time() + 5
        while time.time() < deadline and _readyz(self.server.url).get("workers_busy", 0) < 1:
            time.sleep(0.02)
        try:
            # Queue 4 is not full: this one waits in the queue, and says so.
            events = []
            Client(self.server.url, timeout=60, retries=0).remesh(v, f, method="tpi", progress=events.append)
        finally:
            hold.join()
        self.assertEqual(events[0]["event"], "queued", events[:3])
        # A client that may not queue: the server's 503 becomes a retry event before each wait.
        busy = Client(self.server.url, timeout=60, retries=3, backoff=0.01, max_backoff=0.02)
        busy.sleep = lambda s: None
        seen = []

        def fake_once(method, url, body, headers, progress=None):
            if len(seen) < 2:
                seen.append(headers["Accept"])
                return 503, {"Retry-After": "0"}, b'{"error": {"code": "busy", "message": "full"}}'
            return 200, None, b'{"event": "result", "mesh": {"vertices": [], "faces": []}}'
        busy._once = fake_once
        events = []
        busy.remesh(v, f, progress=events.append)
        self.assertEqual([e["event"] for e in events], ["retry", "retry"])
        self.assertEqual(events[0]["status"], 503)
        self.assertTrue(seen[0].startswith("application/x-ndjson"), seen)

    def test_cli_draws_a_progress_bar_on_stderr(self):
        v, f = height_field(20, kind="dome")
        src = os.path.join(self.tmp.name, "progress_in.obj")
        write_obj(v, src, faces=f)
        env = dict(os.environ, PYTHONPATH=CLIENT_DIR)
        p = subprocess.run([sys.executable, "-m", "dupin_client", "--server", self.server.url, "remesh", src],
                           env=env, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        for stage in ("validate", "field", "planarize", "measure"):
            self.assertIn("dupin: {}...".format(stage), p.stderr)
        p = subprocess.run([sys.executable, "-m", "dupin_client", "--server", self.server.url, "remesh", src,
                            "--no-progress"], env=env, capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("dupin: validate", p.stderr)

    def test_progress_bar_on_a_terminal(self):
        from dupin_client.progress import ProgressBar
        import io

        class Tty(io.StringIO):
            def isatty(self):
                return True
        out = Tty()
        bar = ProgressBar(out, width=10)
        bar({"event": "stage", "stage": "planarize", "status": "start"})
        bar({"event": "progress", "stage": "planarize", "fraction": 0.4})
        bar({"event": "alive"})
        bar({"event": "retry", "status": 503, "wait": 1.5, "attempt": 1})
        bar.close()
        lines = out.getvalue().split("\r\033[K")
        self.assertEqual(lines[2], "dupin: [####------] planarize 40%")
        self.assertEqual(lines[3], "dupin: server busy (HTTP 503): retry 1 in 1.5 s\n")


class ObjUnitTest(unittest.TestCase):
    def test_obj_roundtrip_and_relative_indices(self):
        text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\nf -4 -3 -2\n"
        v, f = read_obj(text, is_text=True)
        self.assertEqual(f, [[0, 1, 2, 3], [0, 1, 2]])
        v2, f2 = read_obj(obj_text(v, f), is_text=True)
        self.assertEqual((v2, f2), (v, f))

    def test_retry_after_parsing(self):
        from dupin_client.client import _retry_after_seconds
        self.assertEqual(_retry_after_seconds("3"), 3.0)
        self.assertIsNone(_retry_after_seconds(None))
        self.assertIsNone(_retry_after_seconds("soon"))
        d = _retry_after_seconds(time.strftime("%a, %d %b %Y %H:%M:%S GMT", time.gmtime(time.time() + 60)))
        self.assertTrue(50 < d <= 61, d)


if __name__ == "__main__":
    unittest.main()
