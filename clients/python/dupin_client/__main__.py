"""Command line: python -m dupin_client remesh in.obj -o out.obj [--hex-size H] [--server URL]
                 python -m dupin_client info | health"""
import argparse
import json
import sys
from dataclasses import fields

from .client import Client, DEFAULT_SERVER
from .errors import DupinError
from .obj import read_obj, write_obj
from .options import Options
from .progress import ProgressBar

_TYPES = {"hex_size": float, "target_faces": int, "curvature_radius": float, "delta_min": float,
          "delta_max": float, "tau": float, "a": float, "umbilic_anisotropy": float, "lambda": float, "planarity_target": float,
          "planarize_iterations": int, "closeness_weight": float, "fairness_weight": float,
          "surface_distance_limit": float, "planarity_tolerance": float, "planarity_tolerance_relative": float,
          "exact_min_angle": float, "projection_iterations": int, "warm_start_iterations": int,
          "weld_tolerance": float, "sliver_fraction": float, "feature_angle": float, "max_faces": int, "timeout_s": float,
          "congruence_tolerance": float, "length_tolerance": float, "sheet_width": float, "sheet_height": float,
          "sheet_spacing": float, "joint_width": float}
_BOOLS = ("deterministic", "compute_distance", "detect_features", "reshape", "smooth_blend", "hold_at_distance_limit", "exact_planes")


def _bool(s):
    if s.lower() in ("1", "true", "yes", "on"):
        return True
    if s.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError("expected true or false, got " + s)


# Largest hex_size the CLI sends without --force, as a fraction of the model's bounding-box
# diagonal: above it a mesh gets a handful of faces, most of them clipped boundary cells.
HEX_SIZE_LIMIT = 0.2


def _connection_args(p, with_defaults):
    """--server/--timeout/--retries, before or after the subcommand. The subcommand's copies have
    no defaults, so they override the top-level values only when given."""
    d = (lambda v: v) if with_defaults else (lambda v: argparse.SUPPRESS)
    p.add_argument("--server", default=d(DEFAULT_SERVER), help="base URL (default $DUPIN_SERVER or {})".format(DEFAULT_SERVER))
    p.add_argument("--timeout", type=float, default=d(600.0), help="seconds per attempt (default 600)")
    p.add_argument("--retries", type=int, default=d(4), help="retries on 502/503 and refused connections (default 4)")


def _parser():
    p = argparse.ArgumentParser(prog="python -m dupin_client",
                                description="Client for the dupin PHex remeshing service.")
    _connection_args(p, True)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("remesh", help="remesh a mesh file")
    _connection_args(r, False)
    r.add_argument("--force", action="store_true",
                   help="send a hex_size above {:.0%} of the model's diagonal anyway".format(HEX_SIZE_LIMIT))
    r.add_argument("input", help="OBJ (or OFF/PLY/STL/DRC/JSON) file")
    r.add_argument("-o", "--output", help="output OBJ (default: print statistics only)")
    r.add_argument("--report", help="write the full JSON answer (minus the mesh) here")
    r.add_argument("--no-progress", action="store_true",
                   help="no progress bar on stderr (stage names, percent done, waits for a busy server)")
    # fabrication stage: either flag asks the server for it
    r.add_argument("--panels", help="write the panel schedule (panels, nodes, beams, panel types) as JSON here")
    r.add_argument("--cut-sheets", dest="cut_sheets", help="write the cut sheets here (.svg or .dxf)")
    for f in fields(Options):
        name = f.metadata.get("name", f.name)
        flag = "--" + name.replace("_", "-")
        if name in _BOOLS:
            r.add_argument(flag, dest=name, type=_bool, metavar="BOOL")
        elif name == "fixed_vertices":
            r.add_argument(flag, dest=name, type=lambda s: [int(x) for x in s.split(",") if x],
                           metavar="I,J,...")
        elif name in _TYPES:
            r.add_argument(flag, dest=name, type=_TYPES[name])
        else:
            r.add_argument(flag, dest=name)
    r.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="any other server parameter (see `info`)")
    _connection_args(sub.add_parser("info", help="print GET /v1/info"), False)
    _connection_args(sub.add_parser("health", help="check /livez and /readyz (exit 0 when ready)"), False)
    return p


def _diagonal(path):
    """Bounding-box diagonal of an OBJ or ASCII OFF file's vertices; None for other formats."""
    lo, hi = [float("inf")] * 3, [float("-inf")] * 3
    low = path.lower()
    if low.endswith(".obj"):
        vertices, _ = read_obj(path)
    elif low.endswith(".off"):
        with open(path, "r", encoding="utf-8", errors="replace") as fh:
            tokens = [t for line in fh for t in line.split("#")[0].split()]
        if not tokens or tokens[0].upper() != "OFF":
            return None
        n = int(tokens[1])
        vertices = [[float(x) for x in tokens[4 + 3 * i:7 + 3 * i]] for i in range(n)]
    else:
        return None
    for v in vertices:
        for k in range(3):
            lo[k], hi[k] = min(lo[k], v[k]), max(hi[k], v[k])
    return sum((h - l) ** 2 for l, h in zip(lo, hi)) ** 0.5 if vertices else None


def _hex_size_refusal(path, hex_size):
    """The message refusing a hex_size that is a large fraction of the model, or None."""
    try:
        hex_size = float(hex_size or 0)
    except ValueError:
        return None  # the server names the bad value
    if hex_size <= 0:
        return None
    diag = _diagonal(path)
    if not diag or hex_size <= HEX_SIZE_LIMIT * diag:
        return None
    return ("hex_size {:g} is {:.0f} % of the model's diagonal ({:.4g}): the result would have only a few faces, "
            "most of them boundary cells. Try --hex-size {:.3g} or smaller, or pass --force.").format(
                hex_size, 100 * hex_size / diag, diag, diag / 20)


def _sheets_format(path):
    """"svg" or "dxf" by the --cut-sheets file's extension (None without one)."""
    if not path:
        return None
    ext = path.rsplit(".", 1)[-1].lower()
    if ext not in ("svg", "dxf"):
        raise OSError("--cut-sheets {}: the file must end in .svg or .dxf".format(path))
    return ext


def _write_fabrication(client, args, result, sheets_fmt, params):
    if args.panels:
        result.write_panels(args.panels)
        st = result.fabrication.get("statistics", {})
        print("fabrication: {} panels of {} types, {} beams of {} lengths".format(
            st.get("panels", 0), st.get("panel_types", 0), st.get("beams", 0), st.get("distinct_lengths", 0)))
    if sheets_fmt:
        # the same request again, answered as sheets (deterministic: the same panels)
        sheet_params = {k: v for k, v in params.items() if k != "include"}
        with open(args.cut_sheets, "w", encoding="utf-8") as fh:
            fh.write(client.cut_sheets_file(args.input, sheets_fmt, **sheet_params))


def main(argv=None):
    args = _parser().parse_args(argv)
    client = Client(args.server, timeout=args.timeout, retries=args.retries)
    try:
        if args.command == "info":
            print(json.dumps(client.info(), indent=2))
            return 0
        if args.command == "health":
            h = client.health()
            print(json.dumps(h))
            return 0 if h.get("live") and h.get("ready") else 1
        params = {}
        for f in fields(Options):
            name = f.metadata.get("name", f.name)
            v = getattr(args, name, None)
            if v is not None:
                params[name] = v
        for kv in args.param:
            if "=" not in kv:
                print("--param expects NAME=VALUE, got " + kv, file=sys.stderr)
                return 2
            k, v = kv.split("=", 1)
            params[k.strip()] = v.strip()
        refusal = None if args.force else _hex_size_refusal(args.input, params.get("hex_size"))
        if refusal:
            print("dupin: " + refusal, file=sys.stderr)
            return 2
        if args.panels:
            params["include"] = "fabrication"
        sheets_fmt = _sheets_format(args.cut_sheets)
        bar = None if args.no_progress else ProgressBar()
        try:
            result = client.remesh_obj(args.input, progress=bar, **params)
        finally:
            if bar is not None:
                bar.close()
        if args.output:
            write_obj(result, args.output)
        _write_fabrication(client, args, result, sheets_fmt, params)
        if args.report:
            report = dict(result.raw)
            report.pop("mesh", None)
            with open(args.report, "w", encoding="utf-8") as fh:
                json.dump(report, fh, indent=1)
        counts = result.face_type_counts()
        print("{} faces ({}), max planarity {:.4g} %, {:.2f} s".format(
            result.num_faces, ", ".join("{} {}".format(n, t) for t, n in sorted(counts.items())),
            result.max_planarity, result.times.get("total", 0.0)))
        fl = result.flatness
        if "max" in fl:
            tol = "{:.3g} model units".format(fl["tolerance"]) if fl.get("tolerance") else \
                "{:.3g} of each face's diameter".format(fl.get("tolerance_relative", 0.0))
            print("flatness: max plane distance {:.3g} model units ({:.3g} of its face's diameter), tolerance {}; "
                  "{} of {} faces above tolerance".format(fl["max"], fl.get("max_relative", 0.0), tol,
                                                         fl.get("faces_above_tolerance", 0), result.num_faces))
        for w in result.warnings:
            print("warning: " + w)
        return 0
    except DupinError as e:
        print("dupin: " + str(e), file=sys.stderr)
        return 3 if 400 <= e.status < 500 else 4
    except OSError as e:
        print("dupin: " + str(e), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
