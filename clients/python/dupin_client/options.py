"""Typed remeshing options: a dataclass for the documented parameters, and a class built at run
time from the server's GET /v1/info (so a newer server's parameters are usable without a new
client). A field left at None is not sent: the server's default applies."""
from dataclasses import dataclass, field, fields, make_dataclass, asdict
from typing import List, Optional, Union

from .errors import DupinError


@dataclass
class Options:
    """The documented parameters (api/options.cpp); None = the server's default (shown here)."""
    method: Optional[str] = None             # "dupin" (default) | "tpi" (tangent-plane baseline)
    hex_size: Optional[float] = None         # hex diameter in model units; 0 = use target_faces
    target_faces: Optional[int] = None       # wanted #hexagons when hex_size = 0; 0 = automatic
    stop_after: Optional[str] = None         # "done" | "extract" | "reshape"
    deterministic: Optional[bool] = None     # true: identical input gives identical output
    compute_distance: Optional[bool] = None  # measure output/input distance (true)
    curvature_radius: Optional[float] = None # normal-cycle radius in mean edge lengths
    detect_features: Optional[bool] = None   # creases sharper than feature_angle: cells split along them (true)
    feature_angle: Optional[float] = None    # crease threshold: angle between face normals, degrees (30)
    feature_edges: Optional[List[List[int]]] = None  # [[i, j], ...] input vertex pairs followed like creases
    feature_polylines: Optional[List[List[List[float]]]] = None  # [[[x, y, z], ...], ...] curves followed like creases
    align_features: Optional[bool] = None    # rows of cells along the feature curves (bricks beside them) (false)
    align_boundary: Optional[bool] = None    # rows of cells along the boundary of an open mesh (false)
    guide_curves: Optional[List[List[List[float]]]] = None  # [[[x, y, z], ...], ...] strokes the rows follow in their band
    guide_radius: Optional[float] = None     # band half-width, model units; 0 = 1.5 cells
    guide_weight: Optional[float] = None     # pull of a guide relative to the curvature's (10)
    guide_hard: Optional[bool] = None        # guides as hard constraints (false)
    # [x, y, z]: rows along it where the curvature does not guide; or one number, their angle in
    # plan (degrees from +X towards +Y)
    orientation: Optional[Union[List[float], float]] = None
    size_field: Optional[List[float]] = None       # target hex diameter per input vertex, model units
    size_multiplier: Optional[List[float]] = None  # factor on the global hex size per input vertex
    attractors: Optional[List[dict]] = None  # [{"points": [[x,y,z],...], "radius": r, "factor": 0.5, "falloff": "linear"}]
    attractor_combine: Optional[str] = None  # "min" (default) | "product"
    max_panel_diameter: Optional[float] = None  # model units, 0 = off: caps the cells; faces above are reported
    min_panel_diameter: Optional[float] = None  # model units, 0 = off
    delta_min: Optional[float] = None        # fraction of faces treated as planar (0.2)
    delta_max: Optional[float] = None        # fraction aligned as hard constraints (0.1)
    tau: Optional[float] = None              # parabolic when min|k| < tau max|k|
    a: Optional[float] = None                # metric anisotropy a in f(x) = 1 + a x / kappa (5)
    umbilic_anisotropy: Optional[float] = None  # damp alignment of near-umbilic elliptic faces (0.2)
    reshape: Optional[bool] = None           # convex / rectangular / concave hexagons (true)
    smooth_blend: Optional[bool] = None      # smooth shape blend across regions
    planarity_tolerance: Optional[float] = None  # flatness in model units: max vertex-to-plane distance (Rhino IsPlanar tol); 0 = relative
    planarity_tolerance_relative: Optional[float] = None  # flatness as a fraction of each face's diameter (1e-4)
    exact_planes: Optional[bool] = None      # vertices onto their faces' plane intersections: flat to round-off
    exact_min_angle: Optional[float] = None  # exact_planes: least spread of a vertex's face normals (degrees, 1)
    planarize_solver: Optional[str] = None   # "guided_projection" (hard flatness) | "local_global" (soft, paper measure)
    projection_iterations: Optional[int] = None  # guided projection: most Gauss-Newton iterations (60)
    warm_start_iterations: Optional[int] = None  # guided projection: local/global steps before it (8)
    planarity_target: Optional[float] = None # local_global solver: stop below this paper planarity (percent)
    planarize_iterations: Optional[int] = None
    closeness_weight: Optional[float] = None
    fairness_weight: Optional[float] = None
    surface_distance_limit: Optional[float] = None  # max vertex distance to the input, fraction of the diagonal (0.005)
    hold_at_distance_limit: Optional[bool] = None   # hold vertices at that limit and go on (true) or stop
    planarize_method: Optional[str] = None   # "plane" | "quad_runs"
    fixed_vertices: Optional[List[int]] = None
    sliver_fraction: Optional[float] = None  # merge boundary cells below this fraction of a cell (0.05)
    extract_overlay: Optional[str] = None    # "clipping" (default) | "arrangement" (CGAL Arrangement_2, slower)
    weld_tolerance: Optional[float] = None
    max_faces: Optional[int] = None
    timeout_s: Optional[float] = None        # per-request deadline (server caps it)
    # fabrication stage (runs with include="fabrication" or Client.cut_sheets); model units, 0 = automatic
    congruence_tolerance: Optional[float] = None  # panels matching within this are one panel type
    length_tolerance: Optional[float] = None      # beam lengths within this count as one length
    sheet_width: Optional[float] = None           # cut-sheet width
    sheet_height: Optional[float] = None          # cut-sheet height
    sheet_spacing: Optional[float] = None         # gap between parts and to the border
    joint_width: Optional[float] = None           # cut outlines offset inward by half of it
    include: Optional[str] = None                 # "fabrication": panels, nodes, beams, panel_types in the answer
    variants: Optional[int] = None                # layout alternatives, 1 to 8 (JSON answers): Result.variants
    variant_seed: Optional[int] = None            # seed of the first layout (0 = the plain one)
    lambda_: Optional[float] = field(default=None, metadata={"name": "lambda"})  # alignment weight

    def to_params(self):
        """The parameters to send: set fields only, under their wire names."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if v is not None:
                out[f.metadata.get("name", f.name)] = v
        return out


_PY_TYPES = {"number": float, "integer": int, "boolean": bool, "string": str, "array": list}


def _spec_table(info):
    """The {"name": {"type", "default", "min", "max", "choices", "description"}} table of /v1/info
    ("min_exclusive" / "max_exclusive" where a bound is excluded)."""
    for key in ("options", "params", "parameters"):
        if isinstance(info.get(key), dict):
            return info[key]
    raise DupinError("bad_response", "GET /v1/info has no options table", None, 0)


def options_from_info(info):
    """A dataclass type whose fields are exactly the server's parameters, defaulting to None
    (server default). Instances have to_params(), validate() (type, range, choices as the server
    declares them) and the class has .specs (the raw table) and .defaults."""
    specs = _spec_table(info)
    cls_fields = []
    for name, spec in specs.items():
        py = _PY_TYPES.get(spec.get("type"), object)
        attr = name + "_" if name in ("lambda",) else name
        cls_fields.append((attr, Optional[py], field(default=None, metadata={"name": name, "spec": spec})))

    def to_params(self):
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if v is not None:
                out[f.metadata["name"]] = v
        return out

    def validate(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if v is None:
                continue
            s, name = f.metadata["spec"], f.metadata["name"]
            t, where = s.get("type"), "params." + name
            if t in ("number", "integer"):
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    raise DupinError("invalid_option", "{} must be a {}".format(name, t), where)
                if t == "integer" and float(v) != int(v):
                    raise DupinError("invalid_option", "{} must be an integer".format(name), where)
                lo, hi = s.get("min"), s.get("max")
                lo_open, hi_open = s.get("min_exclusive", False), s.get("max_exclusive", False)
                if lo is not None and hi is not None and not (
                        (lo < v if lo_open else lo <= v) and (v < hi if hi_open else v <= hi)):
                    raise DupinError("invalid_option", "{} must be in {}{}, {}{} (got {})".format(
                        name, "(" if lo_open else "[", lo, hi, ")" if hi_open else "]", v), where)
            elif t == "boolean" and not isinstance(v, bool):
                raise DupinError("invalid_option", "{} must be a boolean".format(name), where)
            elif t == "string":
                if s.get("choices") and v not in s["choices"]:
                    raise DupinError("invalid_option", "{} must be one of {} (got {!r})".format(
                        name, ", ".join(s["choices"]), v), where)
        return self

    cls = make_dataclass("ServerOptions", cls_fields,
                         namespace={"to_params": to_params, "validate": validate})
    cls.specs = specs
    cls.defaults = {n: s.get("default") for n, s in specs.items()}
    return cls


def as_params(options=None, params=None):
    """Merges an Options-like object (anything with to_params(), or a dict) with keyword params;
    keywords win. Python-safe names are mapped back ("lambda_" -> "lambda", "hex-size" ok)."""
    out = {}
    if options is not None:
        out.update(options.to_params() if hasattr(options, "to_params") else dict(options))
    for k, v in (params or {}).items():
        if v is None:
            continue
        k = k.replace("-", "_")
        if k.endswith("_") and k[:-1] in ("lambda",):
            k = k[:-1]
        out[k] = v
    return out
