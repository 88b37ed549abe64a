#! python3
# env: C:/dupin/clients/python
# ^ Rhino 8 script editor: put the path of your dupin checkout's clients/python folder above
#   (it adds the folder to sys.path), or set the environment variable DUPIN_CLIENT_PATH.
"""dupin remesh: a Rhino 8 Grasshopper Python 3 script component (clients/grasshopper/README.md).

Inputs  (type hints): mesh (Mesh), hex_size (float), method (str), target_faces (int),
                      params (str: extra parameters, JSON or name=value lines), server (str), run (bool),
                      tolerance (float: flatness in model units; unwired = the Rhino document's
                      absolute tolerance, 0 = relative to each face's diameter),
                      fabrication (bool: also run the fabrication stage, docs/fabrication.md),
                      feature_angle (float: degrees between the faces' normals from which an edge is a
                      crease), align_features (bool: rows of cells along the feature curves),
                      align_boundary (bool: rows of cells along the boundary), feature_polylines
                      (list of polylines / curves, List Access: followed like creases);
                      guidance (docs/guidance.md): attractor_points (Point3d, List Access),
                      attractor_curves (polylines / curves, List Access), attractor_radius,
                      attractor_factor (float, or one per attractor: points first, then curves),
                      attractor_falloff (str: linear | smooth), guide_curves (polylines / curves,
                      List Access), guide_radius, guide_weight (float), guide_hard (bool),
                      orientation (Vector3d) or orientation_angle (float: the rows' angle in plan,
                      degrees from +X towards +Y), max_panel_diameter, min_panel_diameter (float)
Outputs:              polylines (closed PHex faces), phex (Mesh with n-gons), planarity (percent per
                      face), distance (per face, to the input surface, % of its bbox diagonal),
                      plane_distance (per face, model units: its vertices' largest distance from its
                      plane), within_tolerance (per face, bool), colors (per face, by plane distance
                      over the tolerance), panels (one coloured mesh per face, for preview),
                      types (per face), stats (text), log (text); with fabrication: outlines (every
                      panel's flat outline laid out on the cut sheets, z = 0, sheet k shifted right
                      by k x (sheet width + spacing); without the joint offset), panel_ids, panel_types (per face: the
                      congruent type's id), beam_lengths (per edge); feature_curves (the creases and
                      given feature curves the result follows, polylines in model units);
                      panel_sizes (text: the panel diameters and the faces above / below the
                      limits), above_max, below_min (face indices), outside_limits (per face, bool)

Only the functions under "RhinoCommon conversions" touch Rhino; the rest is plain Python, tested
outside Rhino with a stand-in module (tests/clients/test_grasshopper.py)."""
import json
import os
import sys


def _import_client():
    try:
        import dupin_client  # noqa: F401
    except ImportError:
        for p in (os.environ.get("DUPIN_CLIENT_PATH"),
                  os.path.join(os.path.dirname(os.path.abspath(globals().get("__file__", "."))), "..", "python")):
            if p and os.path.isdir(p) and p not in sys.path:
                sys.path.append(p)
        import dupin_client  # noqa: F401
    return sys.modules["dupin_client"]


# ---- plain Python ---------------------------------------------------------------------------
PLANARITY_LIMIT = 1.0  # percent: the accepted limit for glass panels (paper §7)
TOLERANCE_KEYS = ("planarity_tolerance", "planarity_tolerance_relative")


def parse_params(text):
    """Extra parameters from a panel: a JSON object, or one name=value per line/semicolon."""
    if not text:
        return {}
    text = str(text).strip()
    if text.startswith(("{", "[")):
        try:
            out = json.loads(text)
        except ValueError as e:
            raise ValueError("params: not valid JSON ({})".format(e))
        if not isinstance(out, dict):
            raise ValueError("params: the JSON must be an object of name: value pairs")
        return out
    out = {}
    for item in text.replace(";", "\n").splitlines():
        item = item.strip()
        if not item or item.startswith("#"):
            continue
        if "=" not in item:
            raise ValueError("params: expected name=value, got '{}'".format(item))
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()  # the server converts strings to the declared types
    return out


def collect_params(hex_size=None, method=None, target_faces=None, params=None, tolerance=None, doc_tolerance=0.0,
                   features=None):
    """The request's parameters: the component's typed inputs win over the params panel. The
    flatness tolerance is the tolerance input (0 = relative), else the panel's, else the
    document's absolute tolerance (doc_tolerance; 0 = none: the server's relative default).
    features: feature_params' dict (feature_angle, align_features, ...), wired inputs only."""
    p = parse_params(params)
    p.update(features or {})
    if hex_size:
        p["hex_size"] = float(hex_size)
    if method:
        p["method"] = str(method)
    if target_faces:
        p["target_faces"] = int(target_faces)
    if tolerance is not None:
        p["planarity_tolerance"] = float(tolerance)
    elif not any(k in p for k in TOLERANCE_KEYS) and doc_tolerance and doc_tolerance > 0:
        p["planarity_tolerance"] = float(doc_tolerance)
    return p


def feature_params(feature_angle=None, align_features=None, align_boundary=None, feature_polylines=None):
    """The feature inputs that are wired (None = unwired: the server's default) as request
    parameters; feature_polylines are point lists [[x, y, z], ...] (curve_points), empty ones
    dropped."""
    p = {}
    if feature_angle is not None:
        p["feature_angle"] = float(feature_angle)
    if align_features is not None:
        p["align_features"] = bool(align_features)
    if align_boundary is not None:
        p["align_boundary"] = bool(align_boundary)
    lines = [[[float(c) for c in q] for q in line] for line in (feature_polylines or []) if len(line) >= 2]
    if lines:
        p["feature_polylines"] = lines
    return p


def _per_item(value, k):
    """The k-th attractor's value of an input that is one value or a list (the last repeated)."""
    if isinstance(value, (list, tuple)):
        return value[min(k, len(value) - 1)] if value else None
    return value


def guidance_params(attractor_points=None, attractor_curves=None, attractor_radius=None, attractor_factor=None,
                    attractor_falloff=None, guide_curves=None, guide_radius=None, guide_weight=None, guide_hard=None,
                    orientation=None, max_panel_diameter=None, min_panel_diameter=None, orientation_angle=None):
    """The guidance inputs that are wired (None = unwired: the server's default) as request
    parameters (docs/guidance.md). attractor_points are [x, y, z] points (each a point attractor),
    attractor_curves and guide_curves point lists [[x, y, z], ...] (curve_points; a curve of one
    point is dropped); radius, factor and falloff are one value, or a list with one per attractor
    (points first, then curves; the last repeated). orientation is [x, y, z] ([0, 0, 0] = none);
    orientation_angle instead, the rows' angle in plan (degrees from +X towards +Y)."""
    p = {}
    lines = [[[float(c) for c in q]] for q in (attractor_points or []) if q is not None]
    lines += [[[float(c) for c in q] for q in line] for line in (attractor_curves or []) if len(line) >= 2]
    if lines:
        if _per_item(attractor_radius, 0) is None:
            raise ValueError("attractor_radius is required with attractor points or curves (model units)")
        attractors = []
        for k, pts in enumerate(lines):
            a = {"points": pts, "radius": float(_per_item(attractor_radius, k))}
            if _per_item(attractor_factor, k) is not None:
                a["factor"] = float(_per_item(attractor_factor, k))
            if _per_item(attractor_falloff, k):
                a["falloff"] = str(_per_item(attractor_falloff, k)).strip().lower()
            attractors.append(a)
        p["attractors"] = attractors
    guides = [[[float(c) for c in q] for q in line] for line in (guide_curves or []) if len(line) >= 2]
    if guides:
        p["guide_curves"] = guides
    for name, value in (("guide_radius", guide_radius), ("guide_weight", guide_weight),
                        ("max_panel_diameter", max_panel_diameter), ("min_panel_diameter", min_panel_diameter)):
        if value is not None:
            p[name] = float(value)
    if guide_hard is not None:
        p["guide_hard"] = bool(guide_hard)
    if orientation is not None and any(float(c) != 0.0 for c in orientation):
        p["orientation"] = [float(c) for c in orientation]
    if orientation_angle is not None:
        if "orientation" in p:
            raise ValueError("give orientation or orientation_angle, not both")
        p["orientation"] = float(orientation_angle)  # the server reads one number as an angle in plan
    return p


def panel_size_report(result, max_panel_diameter=None, min_panel_diameter=None):
    """The server's panel-size report: {"text", "above_max", "below_min", "outside_limits"}. The
    text gives the face diameters (largest vertex-to-vertex distance, model units) and how many
    faces are above / below the limits that were set; the lists are face indices (the server sends
    at most 1,000 each; the text counts them all) and one bool per face (empty without a limit)."""
    ps = result.statistics.get("panel_size") or {}
    d = ps.get("diameter") or {}
    out = {"text": "", "above_max": list(ps.get("above_max", [])), "below_min": list(ps.get("below_min", [])),
           "outside_limits": [bool(f["outside_size_limits"]) for f in result.raw.get("faces", [])
                              if "outside_size_limits" in f]}
    if not d:
        out["text"] = "panel sizes: not reported by the server"
        return out
    lines = ["panel diameter (model units): min {:.3g}, median {:.3g}, max {:.3g}".format(
        d.get("min", 0.0), d.get("median", 0.0), d.get("max", 0.0))]
    if max_panel_diameter:
        lines.append("{} faces above max_panel_diameter {:.3g}".format(ps.get("faces_above_max", 0), max_panel_diameter))
    if min_panel_diameter:
        lines.append("{} faces below min_panel_diameter {:.3g}".format(ps.get("faces_below_min", 0), min_panel_diameter))
    out["text"] = "\n".join(lines)
    return out


def _diameter(points):
    return max((sum((a[k] - b[k]) ** 2 for k in range(3)) ** 0.5 for a in points for b in points), default=0.0)


def face_tolerances(result):
    """Per face, the flatness tolerance in model units the server held it to: the absolute
    tolerance, or the relative one times the face's diameter (the server's, plane_distance over
    plane_distance_relative, where that is defined)."""
    fl = result.flatness
    tol = float(fl.get("tolerance") or 0.0)
    rel = float(fl.get("tolerance_relative") or 0.0)
    out = []
    for i, f in enumerate(result.faces):
        if tol > 0:
            out.append(tol)
            continue
        d, dr = result.plane_distance[i], result.plane_distance_relative[i]
        diameter = d / dr if d and dr else _diameter([result.vertices[v] for v in f])
        out.append(rel * diameter)
    return out


def flag_within_tolerance(result, tolerances, rhino_ok=None):
    """Per face: the server's flag (or plane_distance <= tolerance when it sent none), and, where
    Rhino's own check ran (rhino_ok: bool per face, None = not run), that too: Rhino fits its
    own plane, and a face it calls non-planar is dropped by Boundary Surfaces whatever the server
    measured."""
    out = []
    for i, tol in enumerate(tolerances):
        ok = result.within_tolerance[i]
        if ok is None:
            d = result.plane_distance[i]
            ok = d is not None and d <= tol
        if rhino_ok is not None and rhino_ok[i] is False:
            ok = False
        out.append(bool(ok))
    return out


def planarity_rgb(p, limit=PLANARITY_LIMIT):
    """Green (0) → yellow (limit/2) → red (≥ limit): a face is red when it is not flat enough."""
    t = max(0.0, min(1.0, float(p) / limit)) if limit > 0 else 1.0
    if t < 0.5:
        return (int(round(510 * t)), 200, 60)
    return (255, int(round(200 * (2 - 2 * t))), 60)


def _newell(points):
    nx = ny = nz = 0.0
    for i, a in enumerate(points):
        b = points[(i + 1) % len(points)]
        nx += (a[1] - b[1]) * (a[2] + b[2])
        ny += (a[2] - b[2]) * (a[0] + b[0])
        nz += (a[0] - b[0]) * (a[1] + b[1])
    return nx, ny, nz


def triangulate(vertices, face):
    """Ear clipping of one polygon in the plane of its Newell normal (concave hexagons too):
    triangles as vertex-index triples, same orientation as the face."""
    face = list(face)
    if len(face) < 3:
        return []
    if len(face) == 3:
        return [tuple(face)]
    pts = [vertices[i] for i in face]
    n = _newell(pts)
    k = max(range(3), key=lambda i: abs(n[i]))
    u, v = (k + 1) % 3, (k + 2) % 3
    s = 1.0 if n[k] >= 0 else -1.0
    p2 = [(p[u], s * p[v]) for p in pts]

    def cross(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    idx = list(range(len(face)))
    tris = []
    guard = 0
    while len(idx) > 3 and guard < 10 * len(face):
        guard += 1
        for j in range(len(idx)):
            i0, i1, i2 = idx[j - 1], idx[j], idx[(j + 1) % len(idx)]
            a, b, c = p2[i0], p2[i1], p2[i2]
            if cross(a, b, c) <= 0:
                continue
            if any(cross(a, b, p2[m]) >= 0 and cross(b, c, p2[m]) >= 0 and cross(c, a, p2[m]) >= 0
                   for m in idx if m not in (i0, i1, i2)):
                continue
            tris.append((face[i0], face[i1], face[i2]))
            idx.pop(j)
            break
        else:
            break  # degenerate: fan over the rest
    for j in range(1, len(idx) - 1):
        tris.append((face[idx[0]], face[idx[j]], face[idx[j + 1]]))
    return tris


def flatness_line(result, rhino_failures=None):
    """Max plane distance against the tolerance, and the faces above it (one line)."""
    fl = result.flatness
    if "max" not in fl:
        return "flatness: not reported by the server"
    tol = "{:.3g} model units".format(fl["tolerance"]) if fl.get("tolerance") else \
        "{:.3g} x face diameter".format(fl.get("tolerance_relative", 0.0))
    line = "max plane distance {:.3g} model units vs tolerance {}: {} of {} faces above".format(
        fl["max"], tol, fl.get("faces_above_tolerance", len(result.faces_above_tolerance())), result.num_faces)
    if rhino_failures:
        line += ", {} more fail Rhino's IsPlanar".format(rhino_failures)
    return line


def sheet_outlines(result):
    """Each panel's outline on its cut sheet as [x, y, 0] points (closed: the first repeated), the
    sheets side by side along x as in the DXF; [] without the fabrication stage's panels."""
    sheets = result.fabrication.get("sheets", {})
    pitch = sheets.get("width", 0.0) + sheets.get("spacing", 0.0)
    out = []
    for p in result.panels:
        if not p.get("outline") or "sheet" not in p:
            continue
        dx, dy = p["sheet"] * pitch + p["sheet_offset"][0], p["sheet_offset"][1]
        pts = [[x + dx, y + dy, 0.0] for x, y in p["outline"]]
        out.append(pts + [pts[0]])
    return out


def fabrication_outputs(result):
    """The plain-data fabrication outputs: outline points, panel ids and types, beam lengths."""
    return {"outline_points": sheet_outlines(result),
            "panel_ids": [p["id"] for p in result.panels],
            "panel_types": [p["type"] for p in result.panels],
            "beam_lengths": [b["length"] for b in result.beams]}


def summarize(result, rhino_failures=None):
    counts = result.face_type_counts()
    lines = [flatness_line(result, rhino_failures),
             "{} faces, max planarity {:.3g} % (limit {} %)".format(result.num_faces, result.max_planarity, PLANARITY_LIMIT)]
    lines += ["  {}: {}".format(t, n) for t, n in sorted(counts.items())]
    st = result.statistics
    structure = st.get("structure", {})
    for key, value in (("num_non_hex", structure.get("num_non_hex")), ("singularities", st.get("singularities"))):
        if value is not None:
            lines.append("  {}: {}".format(key, value))
    if "features" in st:
        lines.append("  feature curves: {}".format(len(result.feature_curves)))
    if "distance" in st:
        lines.append("  max distance to the input: {:.3g} % of its diagonal".format(st["distance"].get("max", 0.0)))
    fl = result.flatness
    if "max_relative" in fl:
        lines.append("  max plane distance: {:.3g} x face diameter (mean {:.3g} x face diameter)".format(
            fl["max_relative"], fl.get("mean_relative", 0.0)))
    if "total" in result.times:
        lines.append("time: {:.2f} s".format(result.times["total"]))
    lines += ["warning: " + w for w in result.warnings]
    return "\n".join(lines)


def stage_message(event):
    """The component message for one progress event ("planarize 40%", "queued", "busy: retry
    in 2 s"), or None for events that change nothing."""
    kind = event.get("event")
    if kind == "stage":
        return "{} {}".format(event.get("stage", "?"), "done" if event.get("status") == "done" else "...")
    if kind == "progress":
        return "{} {:.0f}%".format(event.get("stage", "?"), 100 * float(event.get("fraction", 0)))
    if kind == "queued":
        return "queued"
    if kind == "retry":
        return "busy: retry in {:.0f} s".format(event.get("wait", 0))
    return None


def remesh_lists(vertices, faces, params, server=None, client=None, on_message=None):
    """One request; raises dupin_client.DupinError with the server's message. on_message(text)
    hears the stage the server is in while it works (the component's Message)."""
    dc = _import_client()
    c = client or dc.Client(server or None, timeout=600, retries=3)
    if on_message is None:
        return c.remesh(vertices, faces, **params)

    def progress(event):
        text = stage_message(event)
        if text is not None:
            on_message(text)
    return c.remesh(vertices, faces, progress=progress, **params)


# ---- RhinoCommon conversions (the only Rhino-specific code) ---------------------------------
def mesh_to_lists(mesh):
    """Rhino Mesh → ([[x,y,z]...], [[a,b,c(,d)]...])."""
    vertices = [[float(p.X), float(p.Y), float(p.Z)] for p in mesh.Vertices]
    faces = []
    for f in mesh.Faces:
        faces.append([f.A, f.B, f.C, f.D] if f.IsQuad else [f.A, f.B, f.C])
    return vertices, faces


def _rg():
    import Rhino.Geometry as rg
    return rg


def document_tolerance():
    """The active Rhino document's absolute tolerance (model units), 0 outside Rhino."""
    try:
        import Rhino
        doc = Rhino.RhinoDoc.ActiveDoc
        if doc is not None:
            return float(doc.ModelAbsoluteTolerance)
    except (ImportError, AttributeError):
        pass
    try:
        import scriptcontext  # in Grasshopper scriptcontext.doc may be the GH document: no tolerance
        return float(scriptcontext.doc.ModelAbsoluteTolerance)
    except (ImportError, AttributeError):
        return 0.0


def rhino_planar(curves, tolerances):
    """Rhino's own Curve.IsPlanar(tolerance) per face polyline; None where RhinoCommon has none."""
    try:
        return [bool(c.IsPlanar(t)) for c, t in zip(curves, tolerances)]
    except AttributeError:
        return None


def _net_int_list(xs):
    try:
        from System.Collections.Generic import List
        out = List[int]()
        for x in xs:
            out.Add(int(x))
        return out
    except ImportError:
        return [int(x) for x in xs]


def to_color(rgb):
    from System.Drawing import Color
    return Color.FromArgb(255, rgb[0], rgb[1], rgb[2])


CURVE_SAMPLES = 64  # points along a smooth feature curve (the server snaps them to mesh edges)


def _xyz(p):
    return [float(p.X), float(p.Y), float(p.Z)]


def curve_points(obj):
    """A polyline, a polyline curve or any curve (sampled) as [[x, y, z], ...]; [] for None."""
    if obj is None:
        return []
    if hasattr(obj, "TryGetPolyline"):
        got = obj.TryGetPolyline()  # Python 3 in Rhino 8: (ok, polyline) for the out parameter
        ok, pl = got if isinstance(got, tuple) else (got is not None, got)
        if ok and pl is not None:
            return [_xyz(p) for p in pl]
    if hasattr(obj, "DivideByCount"):
        ts = list(obj.DivideByCount(CURVE_SAMPLES, True) or [])
        pts = [_xyz(obj.PointAt(t)) for t in ts]
        if pts and getattr(obj, "IsClosed", False):
            pts.append(pts[0])
        return pts
    return [_xyz(p) for p in obj]  # a Polyline: a list of Point3d


def vector_xyz(obj):
    """A Vector3d (or Point3d, or [x, y, z]) as [x, y, z]; None for None."""
    if obj is None:
        return None
    if hasattr(obj, "X"):
        return _xyz(obj)
    return [float(c) for c in obj]


def _curves(obj):
    """A List Access curve input as point lists; one curve on an Item Access input is a list of one."""
    if hasattr(obj, "PointAt") or hasattr(obj, "TryGetPolyline"):
        obj = [obj]
    return [curve_points(c) for c in (obj or []) if c is not None]


def _points(obj):
    """A List Access point input as [x, y, z] lists; one point on an Item Access input too."""
    if obj is None:
        return []
    if hasattr(obj, "X"):
        obj = [obj]
    return [_xyz(q) if hasattr(q, "X") else [float(c) for c in q] for q in obj if q is not None]


def points_curve(points):
    rg = _rg()
    return rg.PolylineCurve([rg.Point3d(*q) for q in points])


def polyline_curve(vertices, face):
    rg = _rg()
    pts = [rg.Point3d(*vertices[i]) for i in face]
    pts.append(rg.Point3d(*vertices[face[0]]))
    return rg.PolylineCurve(pts)


def ngon_mesh(vertices, faces):
    """Rhino Mesh with one n-gon per PHex face (its triangles underneath)."""
    rg = _rg()
    m = rg.Mesh()
    for v in vertices:
        m.Vertices.Add(v[0], v[1], v[2])
    for f in faces:
        ids = [m.Faces.AddFace(a, b, c) for a, b, c in triangulate(vertices, f)]
        if len(f) > 3:
            m.Ngons.AddNgon(rg.MeshNgon.Create(_net_int_list(f), _net_int_list(ids)))
    m.Normals.ComputeNormals()
    return m


def face_panel(vertices, face, color):
    """One face as its own small mesh coloured `color` (Custom Preview shows per-face colours)."""
    m = ngon_mesh([vertices[i] for i in face], [list(range(len(face)))])
    m.VertexColors.CreateMonotoneMesh(color)
    return m


# ---- the component --------------------------------------------------------------------------
# The last answer, kept across solutions: with `run` on a Button (True only while pressed) a
# slider drag re-solves the component without a request each tick; the outputs stay, marked
# stale when the inputs no longer match them. `sticky` is scriptcontext.sticky inside Grasshopper.
_LAST_KEY = "dupin_gh.last"


def _request_key(vertices, faces, params, server):
    return json.dumps([vertices, faces, params, server or ""], sort_keys=True)


GUIDANCE_INPUTS = ("attractor_points", "attractor_curves", "attractor_radius", "attractor_factor", "attractor_falloff",
                   "guide_curves", "guide_radius", "guide_weight", "guide_hard", "orientation",
                   "max_panel_diameter", "min_panel_diameter", "orientation_angle")


def run_component(mesh, hex_size=None, method=None, target_faces=None, params=None, server=None, run=True, client=None,
                  tolerance=None, sticky=None, on_message=None, fabrication=False, feature_angle=None,
                  align_features=None, align_boundary=None, feature_polylines=None, guidance=None):
    """guidance: the wired GUIDANCE_INPUTS by name, as Grasshopper hands them (Point3d, curves,
    Vector3d, numbers)."""
    out = {"polylines": [], "phex": None, "planarity": [], "distance": [], "plane_distance": [], "within_tolerance": [],
           "colors": [], "panels": [], "types": [], "stats": "", "log": "", "message": "",
           "outlines": [], "panel_ids": [], "panel_types": [], "beam_lengths": [], "feature_curves": [],
           "panel_sizes": "", "above_max": [], "below_min": [], "outside_limits": []}
    sticky = sticky if sticky is not None else {}
    if mesh is None:
        out["log"] = "no input mesh"
        return out
    dc = _import_client()
    vertices, faces = mesh_to_lists(mesh)
    try:
        features = feature_params(feature_angle, align_features, align_boundary, _curves(feature_polylines))
        g = dict(guidance or {})
        for name in ("attractor_curves", "guide_curves"):
            g[name] = _curves(g.get(name))
        g["attractor_points"] = _points(g.get("attractor_points"))
        g["orientation"] = vector_xyz(g.get("orientation"))
        features.update(guidance_params(**g))
        p = collect_params(hex_size, method, target_faces, params, tolerance, document_tolerance(), features)
    except (ValueError, TypeError) as e:  # a malformed params panel: say so, never throw
        out["log"] = str(e)
        out["message"] = "params error"
        return out
    if fabrication:
        p["include"] = "fabrication"
    key = _request_key(vertices, faces, p, server)
    last = sticky.get(_LAST_KEY)
    if not run:
        if not last:
            out["log"] = "press run (a Button, or a Toggle set to True) to remesh"
            return out
        kept = dict(last["out"])
        if last["key"] != key:
            kept["log"] = "stale: the inputs changed since this result; press run to remesh\n" + kept["log"]
            kept["message"] = "stale: press run"
        return kept
    try:
        result = remesh_lists(vertices, faces, p, server, client, on_message)
    except dc.DupinError as e:
        out["log"] = "dupin: " + str(e)
        out["message"] = "error"
        return out
    out["polylines"] = [polyline_curve(result.vertices, f) for f in result.faces]
    tols = face_tolerances(result)
    planar = rhino_planar(out["polylines"], tols)
    ok = flag_within_tolerance(result, tols, planar)
    server_ok = flag_within_tolerance(result, tols)
    rhino_failures = sum(1 for a, b in zip(server_ok, ok) if a and not b)
    measured = all(d is not None for d in result.plane_distance) and result.num_faces > 0
    if measured:  # green → red at the tolerance: the faces to fix stand out
        rgb = [planarity_rgb(d, t) if good else planarity_rgb(1, 1)
               for d, t, good in zip(result.plane_distance, tols, ok)]
    else:  # an older server: the paper measure against its 1 % limit
        rgb = [planarity_rgb(p) for p in result.planarity]
    out["phex"] = ngon_mesh(result.vertices, result.faces)
    out["planarity"] = list(result.planarity)
    out["distance"] = [d if d is not None else 0.0 for d in result.distance]
    out["plane_distance"] = [d if d is not None else 0.0 for d in result.plane_distance]
    out["within_tolerance"] = ok
    out["colors"] = [to_color(c) for c in rgb]
    out["panels"] = [face_panel(result.vertices, f, c) for f, c in zip(result.faces, out["colors"])]
    out["types"] = list(result.face_types)
    sizes = panel_size_report(result, p.get("max_panel_diameter"), p.get("min_panel_diameter"))
    out["panel_sizes"], out["above_max"], out["below_min"] = sizes["text"], sizes["above_max"], sizes["below_min"]
    out["outside_limits"] = sizes["outside_limits"]
    out["stats"] = summarize(result, rhino_failures)
    if p.get("max_panel_diameter") or p.get("min_panel_diameter"):
        out["stats"] += "\n" + sizes["text"]
    out["log"] = "ok: " + out["stats"].splitlines()[0]
    out["feature_curves"] = [points_curve(c) for c in result.feature_curves if len(c) >= 2]
    if result.panels:
        fab = fabrication_outputs(result)
        out["outlines"] = [points_curve(pts) for pts in fab.pop("outline_points")]
        out.update(fab)
    fl = result.flatness
    if "max" in fl:
        above = sum(1 for x in ok if not x)
        out["message"] = "max {:.2g} / tol {}{}".format(
            fl["max"], "{:.2g}".format(fl["tolerance"]) if fl.get("tolerance") else "rel {:.2g}".format(fl.get("tolerance_relative", 0.0)),
            ", {} above".format(above) if above else "")
    sticky[_LAST_KEY] = {"key": key, "out": dict(out)}
    return out


if "ghenv" in globals():  # inside Grasshopper: inputs are globals, outputs are assigned back
    _g = globals()
    try:
        import scriptcontext as _sc
        _sticky = _sc.sticky
    except (ImportError, AttributeError):
        _sticky = None
    def _show_stage(text):
        # The solve runs on Rhino's UI thread: redraw the component and let the canvas paint.
        try:
            ghenv.Component.Message = text  # noqa: F821
            ghenv.Component.OnDisplayExpired(True)  # noqa: F821
            import Rhino
            Rhino.RhinoApp.Wait()
        except (AttributeError, ImportError):
            pass

    _o = run_component(_g.get("mesh"), _g.get("hex_size"), _g.get("method"), _g.get("target_faces"),
                       _g.get("params"), _g.get("server"), _g.get("run", True), tolerance=_g.get("tolerance"),
                       sticky=_sticky, on_message=_show_stage, fabrication=bool(_g.get("fabrication")),
                       feature_angle=_g.get("feature_angle"), align_features=_g.get("align_features"),
                       align_boundary=_g.get("align_boundary"), feature_polylines=_g.get("feature_polylines"),
                       guidance={k: _g.get(k) for k in GUIDANCE_INPUTS})
    polylines, phex, planarity, colors = _o["polylines"], _o["phex"], _o["planarity"], _o["colors"]
    panels, types, stats, log = _o["panels"], _o["types"], _o["stats"], _o["log"]
    distance, plane_distance, within_tolerance = _o["distance"], _o["plane_distance"], _o["within_tolerance"]
    outlines, panel_ids, panel_types, beam_lengths = _o["outlines"], _o["panel_ids"], _o["panel_types"], _o["beam_lengths"]
    feature_curves = _o["feature_curves"]
    panel_sizes, above_max, below_min, outside_limits = (_o["panel_sizes"], _o["above_max"], _o["below_min"],
                                                         _o["outside_limits"])
    try:  # the text under the component: flatness at a glance
        ghenv.Component.Message = _o["message"]  # noqa: F821 (ghenv exists inside Grasshopper)
    except AttributeError:
        pass
