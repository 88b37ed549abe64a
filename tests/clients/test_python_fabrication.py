"""dupin_client's fabrication calls against a real dupin-server: include="fabrication" in a
remesh, the cut sheets as SVG (parsed as XML here, every outline checked against the panel
schedule) and DXF, and the command line's --panels / --cut-sheets."""
import json
import os
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

from dupin_test_server import run_cli, REPO, TestServer, height_field

from dupin_client import Client, DupinError, write_obj

CLIENT_DIR = os.path.join(REPO, "clients", "python")
SVG = "{http://www.w3.org/2000/svg}"


class FabricationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = TestServer(workers=1, queue=4).__enter__()
        cls.client = Client(cls.server.url, timeout=120, retries=1)
        cls.tmp = tempfile.TemporaryDirectory()
        cls.mesh = height_field(8, kind="dome")

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        cls.tmp.cleanup()

    def test_include_fabrication(self):
        v, f = self.mesh
        r = self.client.remesh(v, f, method="tpi", include="fabrication")
        self.assertEqual(len(r.panels), r.num_faces)
        self.assertEqual(len(r.nodes), len(r.vertices))
        self.assertGreater(len(r.beams), r.num_faces)
        for p in r.panels:
            self.assertEqual(len(p["outline"]), len(p["vertices"]))
            self.assertGreater(p["area"], 0)
        self.assertEqual(r.fabrication["statistics"]["panel_types"], len(r.panel_types))
        # off by default
        plain = self.client.remesh(v, f, method="tpi")
        self.assertEqual(plain.panels, [])
        self.assertEqual(plain.fabrication, {})

    def test_svg_outlines_match_the_panels(self):
        v, f = self.mesh
        r = self.client.remesh(v, f, method="tpi", include="fabrication")
        svg = self.client.cut_sheets(v, f, "svg", method="tpi")
        root = ET.fromstring(svg)
        self.assertEqual(root.tag, SVG + "svg")
        panels = {p["id"]: p for p in r.panels}
        seen = 0
        for g in root.findall(SVG + "g"):
            sheet = int(g.get("id").split("-")[1])
            for poly in g.findall(SVG + "polygon"):
                p = panels[int(poly.get("data-panel"))]
                self.assertEqual(p["sheet"], sheet)
                pts = [tuple(map(float, xy.split(","))) for xy in poly.get("points").split()]
                self.assertEqual(len(pts), len(p["outline"]))
                ox, oy = p["sheet_offset"]
                for (x, y), (u, w) in zip(pts, p["outline"]):
                    self.assertAlmostEqual(x, u + ox, delta=1e-9)
                    self.assertAlmostEqual(y, w + oy, delta=1e-9)
                seen += 1
        self.assertEqual(seen, len(r.panels))
        self.assertEqual(len(root.findall(".//" + SVG + "text")), len(r.panels))

    def test_dxf_and_bad_format(self):
        v, f = self.mesh
        dxf = self.client.cut_sheets(v, f, "dxf", method="tpi", joint_width=0.01)
        self.assertIn("AC1009", dxf)
        self.assertTrue(dxf.rstrip().endswith("EOF"))
        with self.assertRaises(DupinError):
            self.client.cut_sheets(v, f, "pdf")
        with self.assertRaises(DupinError) as e:
            self.client.cut_sheets(v, f, "svg", joint_width=-1)
        self.assertEqual(e.exception.field, "params.joint_width")

    def test_cli_panels_and_cut_sheets(self):
        v, f = self.mesh
        src = os.path.join(self.tmp.name, "in.obj")
        panels = os.path.join(self.tmp.name, "panels.json")
        sheets = os.path.join(self.tmp.name, "sheets.svg")
        write_obj(v, src, faces=f)
        run = lambda *a: run_cli(self.server.url, *a)
        p = run("remesh", src, "--method", "tpi", "--panels", panels, "--cut-sheets", sheets, "--sheet-width", "20")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("fabrication: ", p.stdout)
        with open(panels) as fh:
            schedule = json.load(fh)
        self.assertEqual(schedule["fabrication"]["sheets"]["width"], 20)
        root = ET.parse(sheets).getroot()
        self.assertEqual(len(root.findall(".//" + SVG + "polygon")), len(schedule["panels"]))
        p = run("remesh", src, "--cut-sheets", os.path.join(self.tmp.name, "x.pdf"))
        self.assertEqual(p.returncode, 2)
        self.assertIn(".svg or .dxf", p.stderr)


if __name__ == "__main__":
    unittest.main()
