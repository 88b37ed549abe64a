"""Command line: python -m dupin_client remesh in.obj -o out.obj --hex-size 1.5 [--server URL]
                 python -m dupin_client info | health"""
import argparse
import json
import sys
from dataclasses import fields

from .client import Client, DEFAULT_SERVER
from .errors import DupinError
from .obj import write_obj
from .options import Options

_TYPES = {"hex_size": float, "target_faces": int, "curvature_radius": float, "delta_min": float,
          "delta_max": float, "tau": float, "a": float, "umbilic_anisotropy": float, "lambda": float, "planarity_target": float,
          "planarize_iterations": int, "closeness_weight": float, "fairness_weight": float,
          "surface_distance_limit": float, "planarity_tolerance": float, "planarity_tolerance_relative": float,
          "exact_min_angle": float, "projection_iterations": int, "warm_start_iterations": int,
          "weld_tolerance": float, "sliver_fraction": float, "max_faces": int, "timeout_s": float}
_BOOLS = ("deterministic", "compute_distance", "reshape", "smooth_blend", "hold_at_distance_limit", "exact_planes")


def _bool(s):
    if s.lower() in ("1", "true", "yes", "on"):
        return True
    if s.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError("expected true or false, got " + s)


def _parser():
    p = argparse.ArgumentParser(prog="python -m dupin_client",
                                description="Client for the dupin PHex remeshing service.")
    p.add_argument("--server", default=DEFAULT_SERVER, help="base URL (default $DUPIN_SERVER or %(default)s)")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds per attempt (default %(default)s)")
    p.add_argument("--retries", type=int, default=4, help="retries on 502/503 (default %(default)s)")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("remesh", help="remesh a mesh file")
    r.add_argument("input", help="OBJ (or OFF/PLY/STL/DRC/JSON) file")
    r.add_argument("-o", "--output", help="output OBJ (default: print statistics only)")
    r.add_argument("--report", help="write the full JSON answer (minus the mesh) here")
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
    sub.add_parser("info", help="print GET /v1/info")
    sub.add_parser("health", help="check /livez and /readyz (exit 0 when ready)")
    return p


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
        result = client.remesh_obj(args.input, **params)
        if args.output:
            write_obj(result, args.output)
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
            print("flatness: max plane distance {:.3g} ({:.3g} of its face's diameter), tolerance {}; "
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
