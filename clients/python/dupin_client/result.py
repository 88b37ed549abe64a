"""Result of a remesh: the PHex mesh plus per-face measures and the server's report."""
from .obj import obj_text, write_obj


class Result:
    """vertices [[x,y,z]...], faces [[i,j,k,...]...] (0-based), per-face planarity (percent, the
    paper's diagonal-distance measure), planarity_before, distance (per face, % of the input's
    bbox diagonal), plane_distance (per face, model units: the largest vertex distance to the
    face's plane, what Rhino's IsPlanar(tol) checks), plane_distance_relative (the same over the
    face's diameter), within_tolerance (per face, against the requested flatness tolerance),
    flatness (the statistics' summary of those), face_types ("hex_convex", ...),
    curvature (per-face class), statistics, validation, times (seconds per stage), warnings,
    feature_curves (the polylines the output follows), and raw (the whole JSON answer)."""

    def __init__(self, data):
        self.raw = data
        mesh = data.get("mesh") or {}
        self.vertices = mesh.get("vertices", [])
        self.faces = mesh.get("faces", [])
        per_face = data.get("faces", [])
        self.planarity = [f.get("planarity", 0.0) for f in per_face]
        self.planarity_before = [f.get("planarity_before", 0.0) for f in per_face]
        # per face: max distance to the input surface, % of its bbox diagonal (None if not measured)
        self.distance = [f.get("distance") for f in per_face]
        self.plane_distance = [f.get("plane_distance") for f in per_face]
        self.plane_distance_relative = [f.get("plane_distance_relative") for f in per_face]
        self.within_tolerance = [f.get("within_tolerance") for f in per_face]
        self.face_types = [f.get("type") for f in per_face]
        self.curvature = [f.get("curvature") for f in per_face]
        self.statistics = data.get("statistics", {})
        self.validation = data.get("validation", {})
        self.times = data.get("times", {})
        self.warnings = data.get("warnings", [])

    @property
    def num_faces(self):
        return len(self.faces)

    @property
    def feature_curves(self):
        """The feature curves the output follows (detected creases, given feature edges and
        polylines) as polylines [[[x, y, z], ...], ...] of input points, model units; a closed one
        repeats its first point. [] when there are none."""
        return (self.raw.get("features") or {}).get("curves", [])

    @property
    def max_planarity(self):
        return max(self.planarity) if self.planarity else 0.0

    @property
    def flatness(self):
        """{"tolerance", "tolerance_relative", "max", "mean", "max_relative", "mean_relative",
        "faces_above_tolerance", "fraction_within_tolerance", ...} (model units)."""
        return self.statistics.get("flatness", {})

    @property
    def max_plane_distance(self):
        """The largest vertex-to-plane distance over all faces, model units."""
        values = [d for d in self.plane_distance if d is not None]
        return max(values) if values else 0.0

    def faces_above_tolerance(self):
        """Indices of the faces the server reports above the flatness tolerance."""
        return [i for i, ok in enumerate(self.within_tolerance) if ok is False]

    def face_type_counts(self):
        """Faces per type, counted from face_types: the same numbers as
        statistics["structure"]["face_types"] (one rule on the server)."""
        counts = {}
        for t in self.face_types:
            counts[t] = counts.get(t, 0) + 1
        return counts

    @property
    def variants(self):
        """With variants above 1: one Result per layout alternative, in seed order (the first is
        this answer's layout), each with its `seed`, mesh, per-face values, statistics and
        warnings; [] otherwise."""
        out = []
        for v in self.raw.get("variants") or []:
            r = Result(v)
            r.seed = v.get("seed")
            out.append(r)
        return out

    # -- fabrication (with include="fabrication"; empty otherwise) -----------------------------
    @property
    def panels(self):
        """Per face: id, vertices, normal, offset, origin, x_axis, y_axis, outline (2D, the panel's
        frame), area, perimeter, diameter, max_plane_distance, planarity, type, face_type,
        inner_angles, outer_angles, sheet, sheet_offset (docs/fabrication.md)."""
        return self.raw.get("panels", [])

    @property
    def nodes(self):
        return self.raw.get("nodes", [])

    @property
    def beams(self):
        return self.raw.get("beams", [])

    @property
    def panel_types(self):
        return self.raw.get("panel_types", [])

    @property
    def fabrication(self):
        """{"statistics", "largest_types", "sheets"}, or {} without include="fabrication"."""
        return self.raw.get("fabrication", {})

    def write_panels(self, path):
        """Writes the panel schedule (panels, nodes, beams, panel_types, fabrication) as JSON."""
        import json
        keys = ("panels", "nodes", "beams", "panel_types", "fabrication")
        with open(path, "w", encoding="utf-8") as fh:
            json.dump({k: self.raw[k] for k in keys if k in self.raw}, fh, separators=(",", ":"))

    def to_obj(self):
        return obj_text(self.vertices, self.faces)

    def write_obj(self, path):
        return write_obj(self, path)

    def __repr__(self):
        return "<dupin Result: {} vertices, {} faces, max planarity {:.4g} %, max plane distance {:.3g} model units, {} warnings>".format(
            len(self.vertices), len(self.faces), self.max_planarity, self.max_plane_distance, len(self.warnings))
