"""Result of a remesh: the PHex mesh plus per-face measures and the server's report."""
from .obj import obj_text, write_obj


class Result:
    """vertices [[x,y,z]...], faces [[i,j,k,...]...] (0-based), per-face planarity (percent, the
    paper's diagonal-distance measure), planarity_before, distance (per face, % of the input's
    bbox diagonal), face_types ("hex_convex", ...),
    curvature (per-face class), statistics, validation, times (seconds per stage), warnings,
    and raw (the whole JSON answer)."""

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
    def max_planarity(self):
        return max(self.planarity) if self.planarity else 0.0

    def face_type_counts(self):
        counts = {}
        for t in self.face_types:
            counts[t] = counts.get(t, 0) + 1
        return counts

    def to_obj(self):
        return obj_text(self.vertices, self.faces)

    def write_obj(self, path):
        return write_obj(self, path)

    def __repr__(self):
        return "<dupin Result: {} vertices, {} faces, max planarity {:.4g} %, {} warnings>".format(
            len(self.vertices), len(self.faces), self.max_planarity, len(self.warnings))
