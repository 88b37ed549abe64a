"""clients/grasshopper/dupin_gh.py outside Rhino: its plain-Python logic, and the whole component
run against a real dupin-server with a stand-in for the RhinoCommon calls (rhino_standin.py)."""
import importlib.util
import os
import unittest

from dupin_test_server import REPO, TestServer, height_field
import rhino_standin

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

    def test_not_run(self):
        self.assertEqual(gh.run_component(None, run=False)["log"], "set run to True to remesh")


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
        for p, col in zip(out["planarity"], out["colors"]):
            self.assertEqual((col.R, col.G, col.B), gh.planarity_rgb(p))
        for panel, col in zip(out["panels"], out["colors"]):
            self.assertTrue(all(vc is col for vc in panel.VertexColors))
        self.assertIn("faces", out["stats"])

    def test_component_reports_server_error(self):
        v, f = height_field(4)
        out = gh.run_component(rhino_mesh(v, f), None, "tpi", None, "a=-1", self.server.url)
        self.assertIn("params.a", out["log"])
        self.assertEqual(out["polylines"], [])


if __name__ == "__main__":
    unittest.main()
