"""clients/grasshopper/dupin_gh.py outside Rhino: its plain-Python logic, and the whole component
run against a real dupin-server with a stand-in for the RhinoCommon calls (rhino_standin.py)."""
import importlib.util
import math
import os
import re
import sys
import unittest

from dupin_test_server import REPO, TestServer, height_field
import rhino_standin

sys.path.insert(0, os.path.join(REPO, "clients", "python"))
from dupin_client import Result  # noqa: E402

rg = rhino_standin.install()
spec = importlib.util.spec_from_file_location("dupin_gh", os.path.join(REPO, "clients", "grasshopper", "dupin_gh.py"))
gh = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gh)


def rhino_mesh(vertices, faces):
    m = rg.Mesh()
    for v in vertices:
        m.Vertices.Add(*v)
    for f in faces:
        m.Faces.AddFace(*f)
    return m


RED = (255, 0, 60)


def face_result(vertices, faces, plane_distance, within, tolerance=0.0, tolerance_relative=1e-4, diameters=None):
    """A server answer for given faces (for the logic that runs on it, without a server)."""
    per_face = []
    for i, d in enumerate(plane_distance):
        f = {"planarity": 0.0, "type": "hex_convex", "plane_distance": d, "within_tolerance": within[i]}
        f["plane_distance_relative"] = d / diameters[i] if diameters else 0.0
        per_face.append(f)
    return Result({"mesh": {"vertices": vertices, "faces": faces}, "faces": per_face,
                   "statistics": {"flatness": {"tolerance": tolerance, "tolerance_relative": tolerance_relative,
                                               "max": max(plane_distance), "max_relative": 0.0,
                                               "faces_above_tolerance": within.count(False)}}})


class FakeClient:
    def __init__(self, result):
        self.result, self.params = result, None

    def remesh(self, vertices, faces, **params):
        self.params = params
        return self.result


def out_structure(server, vertices, faces):
    """The server's own structure statistics for a tpi remesh (what the component's stats show)."""
    from dupin_client import Client
    return Client(server, timeout=120).remesh(vertices, faces, method="tpi").statistics["structure"]


def signed_area_2d(vertices, tri):
    a, b, c = (vertices[i] for i in tri)
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


class LogicTest(unittest.TestCase):
    def test_params(self):
        self.assertEqual(gh.parse_params('{"a": 2, "reshape": false}'), {"a": 2, "reshape": False})
        self.assertEqual(gh.parse_params("a=2\nlambda = 0.3; # note\n"), {"a": "2", "lambda": "0.3"})
        with self.assertRaises(ValueError):
            gh.parse_params("a 2")
        self.assertEqual(gh.collect_params(1.5, "tpi", 0, "a=2; hex_size=9"),
                         {"a": "2", "hex_size": 1.5, "method": "tpi"})

    def test_tolerance_params(self):
        # The tolerance input wins; 0 is sent (relative to the face diameter), not dropped.
        self.assertEqual(gh.collect_params(tolerance=0.002, params="planarity_tolerance=9", doc_tolerance=0.001),
                         {"planarity_tolerance": 0.002})
        self.assertEqual(gh.collect_params(tolerance=0, doc_tolerance=0.001), {"planarity_tolerance": 0.0})
        # Unwired: the document's tolerance, unless the params panel names one.
        self.assertEqual(gh.collect_params(doc_tolerance=0.001), {"planarity_tolerance": 0.001})
        self.assertEqual(gh.collect_params(params="planarity_tolerance_relative=1e-5", doc_tolerance=0.001),
                         {"planarity_tolerance_relative": "1e-5"})
        self.assertEqual(gh.collect_params(doc_tolerance=0.0), {})

    def test_document_tolerance(self):
        self.assertEqual(gh.document_tolerance(), 0.0)
        rhino_standin.RhinoDoc.ActiveDoc = rhino_standin.RhinoDoc(0.01)
        try:
            self.assertEqual(gh.document_tolerance(), 0.01)
        finally:
            rhino_standin.RhinoDoc.ActiveDoc = None

    def test_face_tolerances_and_flags(self):
        v = [[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0], [4, 0, 0], [4, 2, 0]]
        faces = [[0, 1, 2, 3], [1, 4, 5, 2]]
        # Relative: each face's tolerance is its diameter (from the server's two plane distances) times it.
        r = face_result(v, faces, [2e-4, 0.0], [True, True], tolerance=0.0, tolerance_relative=1e-4, diameters=[2.5, 1.0])
        t = gh.face_tolerances(r)
        self.assertAlmostEqual(t[0], 2.5e-4)
        self.assertAlmostEqual(t[1], 8 ** 0.5 * 1e-4)  # no plane distance: the face's own diameter
        r = face_result(v, faces, [2e-4, 3e-3], [True, False], tolerance=1e-3)
        self.assertEqual(gh.face_tolerances(r), [1e-3, 1e-3])
        self.assertEqual(gh.flag_within_tolerance(r, [1e-3, 1e-3]), [True, False])
        # Rhino's own check overrides a pass, never a failure.
        self.assertEqual(gh.flag_within_tolerance(r, [1e-3, 1e-3], [False, True]), [False, False])
        line = gh.flatness_line(r, 1)
        self.assertIn("max plane distance 0.003 model units vs tolerance 0.001 model units", line)
        self.assertIn("1 of 2 faces above", line)
        self.assertIn("1 more fail Rhino's IsPlanar", line)

    def test_component_runs_rhinos_planarity_check(self):
        # The server calls both faces flat, but one polyline is bent by 0.01: the component's own
        # IsPlanar(tol) must catch it, flag it and colour it red.
        v = [[0, 0, 0], [2, 0, 0], [2, 2, 0.01], [0, 2, 0], [4, 0, 0], [4, 2, 0], [2, 2, 0]]
        r = face_result(v, [[0, 1, 2, 3], [1, 4, 5, 6]], [1e-4, 1e-4], [True, True], tolerance=1e-3)
        fake = FakeClient(r)
        out = gh.run_component(rhino_mesh(v[:3], [[0, 1, 2]]), client=fake, tolerance=1e-3)
        self.assertEqual(fake.params, {"planarity_tolerance": 1e-3})
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        self.assertEqual(out["within_tolerance"], [False, True])
        self.assertEqual((out["colors"][0].R, out["colors"][0].G, out["colors"][0].B), RED)
        self.assertNotEqual((out["colors"][1].R, out["colors"][1].G, out["colors"][1].B), RED)
        self.assertIn("1 more fail Rhino's IsPlanar", out["stats"])
        self.assertIn("1 above", out["message"])

    def test_standin_is_planar(self):
        # The stand-in's check must reject what it should, or the component tests prove nothing.
        bent = gh.polyline_curve([[0, 0, 0], [1, 0, 0], [1, 1, 0.01], [0, 1, 0]], [0, 1, 2, 3])
        self.assertFalse(bent.IsPlanar(0.001))
        self.assertTrue(bent.IsPlanar(0.01))

    def test_colors(self):
        self.assertEqual(gh.planarity_rgb(0), (0, 200, 60))
        self.assertEqual(gh.planarity_rgb(5), (255, 0, 60))
        r0, g0, _ = gh.planarity_rgb(0.25)
        r1, g1, _ = gh.planarity_rgb(0.75)
        self.assertLess(r0, r1 + 1)
        self.assertGreater(g0, g1)

    def test_triangulate_concave_hexagon(self):
        # An arrow-shaped (concave) hexagon, tilted out of the xy plane: a fan from vertex 0
        # would cover area outside the polygon.
        flat = [(0, 0), (2, 0), (2, 2), (1, 1), (0, 2), (-0.5, 1)]
        v = [(x, y, 0.3 * x) for x, y in flat]
        tris = gh.triangulate(v, range(6))
        self.assertEqual(len(tris), 4)
        areas = [signed_area_2d(flat, t) for t in tris]
        self.assertTrue(all(a > 0 for a in areas), areas)
        self.assertAlmostEqual(sum(areas), 3.5, places=12)
        # Reversed orientation is kept reversed.
        rev = gh.triangulate(v, list(reversed(range(6))))
        self.assertTrue(all(signed_area_2d(flat, t) < 0 for t in rev))

    def test_conversions(self):
        m = rhino_mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]])
        m.Faces.AddFace(0, 1, 2, 3)
        v, f = gh.mesh_to_lists(m)
        self.assertEqual(f, [[0, 1, 2], [0, 2, 3], [0, 1, 2, 3]])
        hexagon = [[1, 0, 0], [.5, .8, 0], [-.5, .8, 0], [-1, 0, 0], [-.5, -.8, 0], [.5, -.8, 0]]
        pm = gh.ngon_mesh(hexagon, [list(range(6))])
        self.assertEqual(len(pm.Faces), 4)
        self.assertEqual(len(pm.Ngons), 1)
        self.assertEqual(pm.Ngons[0].vertices, list(range(6)))
        self.assertEqual(pm.Ngons[0].faces, [0, 1, 2, 3])
        c = gh.polyline_curve(hexagon, list(range(6)))
        self.assertTrue(c.IsClosed)
        self.assertEqual(c.PointCount, 7)

    def test_feature_inputs_become_params(self):
        # Unwired (None): nothing sent, the server's defaults hold; typed inputs win over the panel.
        self.assertEqual(gh.feature_params(), {})
        line = rg.PolylineCurve([rg.Point3d(0, 0, 0), rg.Point3d(1, 0, 0), rg.Point3d(2, 0, 1)])
        circle = rg.NurbsCurve(lambda t: (math.cos(2 * math.pi * t), math.sin(2 * math.pi * t), 0.0))
        self.assertEqual(gh.curve_points(line), [[0, 0, 0], [1, 0, 0], [2, 0, 1]])
        self.assertEqual(gh.curve_points([rg.Point3d(0, 0, 0), rg.Point3d(0, 1, 0)]), [[0, 0, 0], [0, 1, 0]])
        ring = gh.curve_points(circle)
        self.assertEqual(len(ring), gh.CURVE_SAMPLES + 1)
        self.assertEqual(ring[0], ring[-1])  # closed: the start repeated
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        fake = FakeClient(face_result(v, [[0, 1, 2]], [0.0], [True]))
        gh.run_component(rhino_mesh(v, [[0, 1, 2]]), params="feature_angle=10; align_features=false", client=fake,
                         feature_angle=45, align_features=True, align_boundary=False, feature_polylines=[line, circle, None])
        self.assertEqual(fake.params["feature_angle"], 45.0)
        self.assertIs(fake.params["align_features"], True)
        self.assertIs(fake.params["align_boundary"], False)
        self.assertEqual(fake.params["feature_polylines"][0], [[0, 0, 0], [1, 0, 0], [2, 0, 1]])
        self.assertEqual(len(fake.params["feature_polylines"]), 2)
        gh.run_component(rhino_mesh(v, [[0, 1, 2]]), client=fake, feature_polylines=line)  # one curve, Item Access
        self.assertEqual(len(fake.params["feature_polylines"]), 1)
        self.assertNotIn("feature_angle", fake.params)

    def test_guidance_inputs_become_params(self):
        self.assertEqual(gh.guidance_params(), {})
        # Points first, then curves; one value for all, or one per attractor with the last repeated.
        p = gh.guidance_params(attractor_points=[[0, 0, 0], [1, 0, 0]], attractor_curves=[[[0, 1, 0], [2, 1, 0]], [[5, 5, 5]]],
                               attractor_radius=[0.5, 0.7], attractor_factor=0.4, attractor_falloff="Smooth",
                               guide_curves=[[[0, 0, 0], [1, 1, 0]], []], guide_radius=0.2, guide_weight=5, guide_hard=False,
                               orientation=[1, 0, 0], max_panel_diameter=0.3, min_panel_diameter=0)
        self.assertEqual(p["attractors"], [
            {"points": [[0, 0, 0]], "radius": 0.5, "factor": 0.4, "falloff": "smooth"},
            {"points": [[1, 0, 0]], "radius": 0.7, "factor": 0.4, "falloff": "smooth"},
            {"points": [[0, 1, 0], [2, 1, 0]], "radius": 0.7, "factor": 0.4, "falloff": "smooth"}])
        self.assertEqual(p["guide_curves"], [[[0, 0, 0], [1, 1, 0]]])
        self.assertEqual((p["guide_radius"], p["guide_weight"], p["guide_hard"]), (0.2, 5.0, False))
        self.assertEqual(p["orientation"], [1.0, 0.0, 0.0])
        self.assertEqual((p["max_panel_diameter"], p["min_panel_diameter"]), (0.3, 0.0))
        self.assertNotIn("orientation", gh.guidance_params(orientation=[0, 0, 0]))  # the zero vector: none
        # An angle in plan goes as one number (the server's other orientation form); never both.
        self.assertEqual(gh.guidance_params(orientation_angle=30)["orientation"], 30.0)
        self.assertEqual(gh.guidance_params(orientation=[0, 0, 0], orientation_angle=0)["orientation"], 0.0)
        with self.assertRaises(ValueError):
            gh.guidance_params(orientation=[1, 0, 0], orientation_angle=30)
        with self.assertRaises(ValueError):
            gh.guidance_params(attractor_points=[[0, 0, 0]])  # no radius

    def test_component_sends_rhino_guidance_inputs(self):
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        fake = FakeClient(face_result(v, [[0, 1, 2]], [0.0], [True]))
        stroke = rg.PolylineCurve([rg.Point3d(0, 0, 0), rg.Point3d(1, 0, 0)])
        gh.run_component(rhino_mesh(v, [[0, 1, 2]]), client=fake, guidance={
            "attractor_points": [rg.Point3d(0.2, 0.2, 0), None], "attractor_curves": stroke, "attractor_radius": 0.5,
            "guide_curves": [stroke, None], "guide_hard": True, "orientation": rg.Vector3d(0, 1, 0),
            "max_panel_diameter": 0.4})
        self.assertEqual([a["points"] for a in fake.params["attractors"]], [[[0.2, 0.2, 0]], [[0, 0, 0], [1, 0, 0]]])
        self.assertEqual(fake.params["guide_curves"], [[[0, 0, 0], [1, 0, 0]]])
        self.assertIs(fake.params["guide_hard"], True)
        self.assertEqual(fake.params["orientation"], [0, 1, 0])
        self.assertEqual(fake.params["max_panel_diameter"], 0.4)
        self.assertNotIn("guide_radius", fake.params)  # unwired: the server's default
        out = gh.run_component(rhino_mesh(v, [[0, 1, 2]]), client=fake, guidance={"attractor_points": [rg.Point3d(0, 0, 0)]})
        self.assertIn("attractor_radius is required", out["log"])
        self.assertEqual(out["message"], "params error")

    def test_panel_size_report(self):
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [3, 0, 0]]
        r = face_result(v, [[0, 1, 2], [1, 3, 2]], [0.0, 0.0], [True, True])
        self.assertEqual(gh.panel_size_report(r)["text"], "panel sizes: not reported by the server")
        r.statistics["panel_size"] = {"diameter": {"min": 1.0, "p10": 1.0, "median": 2.0, "p90": 3.0, "max": 3.16},
                                      "faces_above_max": 1, "faces_below_min": 0, "above_max": [1], "below_min": []}
        r.raw["faces"][0]["outside_size_limits"] = False
        r.raw["faces"][1]["outside_size_limits"] = True
        rep = gh.panel_size_report(r, max_panel_diameter=2.5)
        self.assertEqual(rep["above_max"], [1])
        self.assertEqual(rep["below_min"], [])
        self.assertEqual(rep["outside_limits"], [False, True])
        self.assertEqual(rep["text"], "panel diameter (model units): min 1, median 2, max 3.16\n"
                                      "1 faces above max_panel_diameter 2.5")
        self.assertIn("0 faces below min_panel_diameter 0.5", gh.panel_size_report(r, None, 0.5)["text"])
        fake = FakeClient(r)
        out = gh.run_component(rhino_mesh(v[:3], [[0, 1, 2]]), client=fake, guidance={"max_panel_diameter": 2.5})
        self.assertEqual(out["above_max"], [1])
        self.assertEqual(out["outside_limits"], [False, True])
        self.assertIn("1 faces above max_panel_diameter 2.5", out["stats"])

    def test_feature_curves_output(self):
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        r = face_result(v, [[0, 1, 2]], [0.0], [True])
        r.raw["features"] = {"curves": [[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[5, 5, 5]]]}
        r.statistics["features"] = {"chains": 1}
        out = gh.run_component(rhino_mesh(v, [[0, 1, 2]]), client=FakeClient(r))
        self.assertEqual(len(out["feature_curves"]), 1)  # a single point is no polyline
        self.assertEqual(out["feature_curves"][0].points, [rg.Point3d(0, 0, 0), rg.Point3d(1, 0, 0), rg.Point3d(1, 1, 0)])
        self.assertIn("feature curves: 2", out["stats"])

    def test_not_run(self):
        self.assertEqual(gh.run_component(None, run=False)["log"], "no input mesh")
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        out = gh.run_component(rhino_mesh(v, [[0, 1, 2]]), run=False, sticky={})
        self.assertIn("press run", out["log"])

    def test_malformed_params_panel_is_reported_not_thrown(self):
        v = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        for panel, words in (('{"a": 2', "not valid JSON"), ("[1, 2]", "must be an object"), ("a 2", "name=value")):
            out = gh.run_component(rhino_mesh(v, [[0, 1, 2]]), params=panel, client=FakeClient(None))
            self.assertIn(words, out["log"], panel)
            self.assertEqual(out["message"], "params error")
            self.assertEqual(out["polylines"], [])


class ComponentTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = TestServer(workers=2, queue=4).__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)

    def test_component_against_server(self):
        v, f = height_field(9, kind="saddle")
        out = gh.run_component(rhino_mesh(v, f), None, "tpi", None, "planarity_target=0.5", self.server.url)
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        n = len(out["polylines"])
        self.assertGreater(n, 10)
        self.assertEqual(len(out["planarity"]), n)
        self.assertEqual(len(out["colors"]), n)
        self.assertEqual(len(out["panels"]), n)
        self.assertEqual(len(out["types"]), n)
        self.assertEqual(len(out["distance"]), n)
        self.assertTrue(all(d >= 0 for d in out["distance"]))
        for c in out["polylines"]:
            self.assertTrue(c.IsClosed)
        phex = out["phex"]
        degrees = [c.PointCount - 1 for c in out["polylines"]]
        self.assertEqual(len(phex.Faces), sum(d - 2 for d in degrees))
        self.assertEqual(len(phex.Ngons), sum(1 for d in degrees if d > 3))
        for ngon, d in zip(phex.Ngons, [d for d in degrees if d > 3]):
            self.assertEqual(len(ngon.vertices), d)
        self.assertEqual(len(out["plane_distance"]), n)
        self.assertEqual(len(out["within_tolerance"]), n)
        # No tolerance wired and no document: the server's relative default, 1e-4 of the diameter.
        self.assertIn("vs tolerance 0.0001 x face diameter", out["stats"])
        for d, ok, col, c in zip(out["plane_distance"], out["within_tolerance"], out["colors"], out["polylines"]):
            tol = 1e-4 * max(((a.X - b.X) ** 2 + (a.Y - b.Y) ** 2 + (a.Z - b.Z) ** 2) ** 0.5
                             for a in c.points for b in c.points)
            self.assertEqual(ok, d <= tol * (1 + 1e-9) and c.IsPlanar(tol), (d, tol))
            self.assertEqual((col.R, col.G, col.B), gh.planarity_rgb(d, tol) if ok else RED)
        for panel, col in zip(out["panels"], out["colors"]):
            self.assertTrue(all(vc is col for vc in panel.VertexColors))
        self.assertIn("faces", out["stats"])
        structure = out_structure(self.server.url, v, f)
        self.assertIn("  num_non_hex: {}".format(structure["num_non_hex"]), out["stats"])
        # The face-type lines are the server's structure counts (one rule for both).
        for t, count in structure["face_types"].items():
            if count:
                self.assertIn("  {}: {}".format(t, count), out["stats"])
        self.assertGreater(structure["face_types"]["boundary_cell"], 0)  # an open height field
        # Every distance line says its unit.
        for line in out["stats"].splitlines():
            if "distance" in line:
                self.assertRegex(line, r"model units|% of its diagonal|x face diameter", line)

    def test_component_message_shows_the_stage_while_the_server_works(self):
        class Component:
            def __init__(self):
                self.messages, self.redraws = [], 0

            @property
            def Message(self):
                return self.messages[-1] if self.messages else ""

            @Message.setter
            def Message(self, text):
                self.messages.append(text)

            def OnDisplayExpired(self, redraw):
                self.redraws += 1

        class Env:
            pass
        env = Env()
        env.Component = Component()
        v, f = height_field(20, kind="dome")
        script = os.path.join(REPO, "clients", "grasshopper", "dupin_gh.py")
        with open(script, encoding="utf-8") as fh:
            code = compile(fh.read(), script, "exec")
        g = {"__name__": "__grasshopper__", "ghenv": env, "mesh": rhino_mesh(v, f), "server": self.server.url}
        exec(code, g)  # noqa: S102 (the component as Grasshopper runs it)
        messages = g["ghenv"].Component.messages
        self.assertTrue(g["log"].startswith("ok"), g["log"])
        for stage in ("validate", "extract", "planarize", "measure"):
            self.assertTrue(any(m.startswith(stage + " ") for m in messages), messages)
        self.assertTrue(any(re.match(r"^(extract|planarize|measure) \d+%$", m) for m in messages), messages)
        self.assertTrue(messages[-1].startswith("max "), messages[-1])  # the flatness once done
        self.assertGreaterEqual(g["ghenv"].Component.redraws, len(messages) - 1)
        self.assertEqual(gh.stage_message({"event": "retry", "wait": 2.2}), "busy: retry in 2 s")
        self.assertIsNone(gh.stage_message({"event": "alive"}))

    def test_component_feature_curves_against_server(self):
        # A gable roof's ridge (a 53 degree crease) comes back as polylines along y = 0, z = 2.5.
        v, f = height_field(12, kind="roof")
        out = gh.run_component(rhino_mesh(v, f), None, None, None, "stop_after=extract", self.server.url,
                               feature_angle=30, align_features=True)
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        self.assertGreaterEqual(len(out["feature_curves"]), 1)
        for c in out["feature_curves"]:
            for q in c.points:
                self.assertAlmostEqual(q.Y, 0.0, places=9)
                self.assertAlmostEqual(q.Z, 2.5, places=9)
        # Above the ridge's angle: no crease; a polyline given across a smooth dome is followed.
        steep = gh.run_component(rhino_mesh(v, f), None, None, None, "stop_after=extract", self.server.url, feature_angle=60)
        self.assertEqual(steep["feature_curves"], [])
        dv, df = height_field(12, kind="dome")
        z = lambda x: math.sqrt(144 - x * x) - 12
        across = rg.PolylineCurve([rg.Point3d(x, 0, z(x)) for x in (-4, -2, 0, 2, 4)])
        given = gh.run_component(rhino_mesh(dv, df), None, None, None, "stop_after=extract", self.server.url,
                                 feature_polylines=[across])
        self.assertTrue(given["log"].startswith("ok"), given["log"])
        self.assertEqual(len(given["feature_curves"]), 1)
        self.assertAlmostEqual(given["feature_curves"][0].points[0].X, -4.0, delta=0.5)

    def test_component_guidance_against_server(self):
        # A gable roof (two flat sides, where the cells are the size planned) with an attractor on
        # its ridge, a guide stroke, an orientation and panel-size limits: the server takes them
        # all, and the faces it reports above / below the limits are the wide / narrow ones
        # (clipped boundary cells are narrow whatever is planned).
        from dupin_client import Client

        class Recording(Client):
            def remesh(self, vertices, faces, **params):
                self.params = params
                self.result = Client.remesh(self, vertices, faces, **params)
                return self.result

        v, f = height_field(16, kind="roof")
        z = lambda x, y: 0.5 * (5 - abs(y))
        c = Recording(self.server.url, timeout=120)
        top, bottom = 1.2, 0.6
        out = gh.run_component(rhino_mesh(v, f), 1.0, None, None, None, client=c, guidance={
            "attractor_points": [rg.Point3d(0, 0, z(0, 0))], "attractor_radius": 3.0, "attractor_factor": 0.6,
            "attractor_falloff": "smooth",
            "guide_curves": [rg.PolylineCurve([rg.Point3d(x, 2, z(x, 2)) for x in (-4, 0, 4)])], "guide_radius": 1.0,
            "orientation": rg.Vector3d(1, 0, 0), "max_panel_diameter": top, "min_panel_diameter": bottom})
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        self.assertEqual(c.params["attractors"][0]["falloff"], "smooth")
        self.assertEqual(len(c.params["guide_curves"][0]), 3)
        self.assertEqual(c.params["orientation"], [1.0, 0.0, 0.0])
        ps = c.result.statistics["panel_size"]
        self.assertLess(ps["size_multiplier"]["min"], 0.9)  # the attractor shrank the cells near it
        self.assertEqual(out["above_max"], ps["above_max"])
        self.assertEqual(out["below_min"], ps["below_min"])
        self.assertGreater(len(out["above_max"]), 0)
        self.assertGreater(len(out["below_min"]), 0)
        n = len(out["polylines"])
        self.assertEqual(len(out["outside_limits"]), n)
        diameter = lambda poly: max(((a.X - b.X) ** 2 + (a.Y - b.Y) ** 2 + (a.Z - b.Z) ** 2) ** 0.5
                                    for a in poly.points for b in poly.points)
        for i, poly in enumerate(out["polylines"]):
            d = diameter(poly)
            self.assertEqual(i in out["above_max"], d > top * (1 + 1e-9), (i, d))
            self.assertEqual(i in out["below_min"], d < bottom * (1 - 1e-9), (i, d))
            self.assertEqual(out["outside_limits"][i], i in out["above_max"] or i in out["below_min"], i)
        self.assertIn("{} faces above max_panel_diameter 1.2".format(len(out["above_max"])), out["panel_sizes"])
        self.assertIn("{} faces below min_panel_diameter 0.6".format(len(out["below_min"])), out["panel_sizes"])
        self.assertIn(out["panel_sizes"], out["stats"])

    def test_component_orientation_angle_against_server(self):
        # On a gable roof's flat sides the rows follow the orientation: the angle 0 is the
        # direction [1, 0, 0] (the same panels), 90 turns them.
        v, f = height_field(16, kind="roof")
        run = lambda g: gh.run_component(rhino_mesh(v, f), 1.0, None, None, None, self.server.url, guidance=g)
        along_x = run({"orientation": rg.Vector3d(1, 0, 0)})
        by_angle, turned = run({"orientation_angle": 0}), run({"orientation_angle": 90})
        for out in (along_x, by_angle, turned):
            self.assertTrue(out["log"].startswith("ok"), out["log"])
        corners = lambda out: [[(p.X, p.Y, p.Z) for p in poly.points] for poly in out["polylines"]]
        self.assertEqual(corners(by_angle), corners(along_x))
        self.assertNotEqual(corners(turned), corners(along_x))

    def test_component_fabrication_outputs(self):
        v, f = height_field(6, kind="dome")
        plain = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, self.server.url)
        self.assertEqual(plain["outlines"], [])
        out = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, self.server.url, fabrication=True)
        n = len(out["polylines"])
        self.assertEqual(out["panel_ids"], list(range(n)))
        self.assertEqual(len(out["panel_types"]), n)
        self.assertEqual(len(out["outlines"]), n)
        self.assertGreater(len(out["beam_lengths"]), n)
        for c, poly in zip(out["outlines"], out["polylines"]):
            self.assertTrue(c.IsClosed)
            self.assertEqual(c.PointCount, poly.PointCount)
            self.assertTrue(all(q.Z == 0.0 for q in c.points))
        # a flat outline keeps its face's side lengths (the face is planar: tpi)
        a, b = out["outlines"][0].points[:2], out["polylines"][0].points
        side = lambda p, q: ((p.X - q.X) ** 2 + (p.Y - q.Y) ** 2 + (p.Z - q.Z) ** 2) ** 0.5
        self.assertAlmostEqual(side(*a), side(b[0], b[1]), delta=1e-6)

    def test_run_on_a_button_keeps_the_last_result_and_marks_it_stale(self):
        v, f = height_field(6, kind="saddle")
        sticky = {}
        first = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, self.server.url, sticky=sticky)
        self.assertTrue(first["log"].startswith("ok"), first["log"])
        # The button released: same inputs, no request, the same outputs.
        kept = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, "http://127.0.0.1:9", run=False, sticky=sticky)
        self.assertEqual(len(kept["polylines"]), len(first["polylines"]))
        self.assertIn("stale", kept["log"])  # the server input changed
        same = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, self.server.url, run=False, sticky=sticky)
        self.assertEqual(same["log"], first["log"])
        moved = gh.run_component(rhino_mesh(v, f), 0.5, "tpi", None, None, self.server.url, run=False, sticky=sticky)
        self.assertEqual(moved["message"], "stale: press run")
        self.assertEqual(len(moved["polylines"]), len(first["polylines"]))

    def test_component_tolerance_check(self):
        # An explicit tolerance in model units, tighter than the default: every face's plane
        # distance below it, every polyline planar at it, all flagged within and none red.
        tol = 1e-5
        v, f = height_field(12, kind="dome")
        out = gh.run_component(rhino_mesh(v, f), None, None, None, None, self.server.url, tolerance=tol)
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        n = len(out["polylines"])
        self.assertGreater(n, 10)
        self.assertEqual(len(out["plane_distance"]), n)
        self.assertTrue(all(0 <= d <= tol for d in out["plane_distance"]), max(out["plane_distance"]))
        self.assertEqual(out["within_tolerance"], [True] * n)
        self.assertTrue(all(c.IsPlanar(tol) for c in out["polylines"]))
        for d, col in zip(out["plane_distance"], out["colors"]):
            self.assertEqual((col.R, col.G, col.B), gh.planarity_rgb(d, tol))
        m = re.search(r"max plane distance (\S+) model units vs tolerance (\S+) model units: 0 of (\d+) faces above", out["stats"])
        self.assertIsNotNone(m, out["stats"])
        self.assertAlmostEqual(float(m.group(1)), max(out["plane_distance"]), delta=0.01 * max(out["plane_distance"]))
        self.assertEqual(float(m.group(2)), tol)
        self.assertEqual(int(m.group(3)), n)
        self.assertTrue(out["message"].startswith("max "), out["message"])
        self.assertIn("tol 1e-05", out["message"])

        # The soft solver at the same tolerance leaves faces above it: flagged, red, counted.
        soft = gh.run_component(rhino_mesh(v, f), None, None, None, "planarize_solver=local_global", self.server.url,
                                tolerance=tol)
        bad = [i for i, ok in enumerate(soft["within_tolerance"]) if not ok]
        self.assertGreater(len(bad), 0)
        for i in bad:
            col = soft["colors"][i]
            self.assertEqual((col.R, col.G, col.B), RED)
        for i, d in enumerate(soft["plane_distance"]):
            if d > tol:
                self.assertIn(i, bad)
        self.assertRegex(soft["stats"], r"\d+ of {} faces above".format(len(soft["polylines"])))
        self.assertIn("above", soft["message"])

    def test_component_uses_document_tolerance(self):
        rhino_standin.RhinoDoc.ActiveDoc = rhino_standin.RhinoDoc(2e-5)
        try:
            v, f = height_field(8, kind="dome")
            out = gh.run_component(rhino_mesh(v, f), None, "tpi", None, None, self.server.url)
        finally:
            rhino_standin.RhinoDoc.ActiveDoc = None
        self.assertTrue(out["log"].startswith("ok"), out["log"])
        self.assertIn("vs tolerance 2e-05 model units:", out["stats"])
        for d, ok in zip(out["plane_distance"], out["within_tolerance"]):
            if d > 2e-5:
                self.assertFalse(ok)

    def test_component_reports_server_error(self):
        v, f = height_field(4)
        out = gh.run_component(rhino_mesh(v, f), None, "tpi", None, "a=-1", self.server.url)
        self.assertIn("params.a", out["log"])
        self.assertEqual(out["polylines"], [])


if __name__ == "__main__":
    unittest.main()
