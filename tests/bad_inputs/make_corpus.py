#!/usr/bin/env python3
"""Bad-input corpus for dupin-server: broken meshes and malformed requests, generated
(nothing big is committed). Python stdlib only.

usage: make_corpus.py OUT_DIR

Writes OUT_DIR/<name>.body for every case and OUT_DIR/cases.json, a list of
  {"name", "file", "path", "content_type", "query", "headers", "expect", "keywords", "repairs", "why"}
where `expect` is
  "4xx"            a 4xx JSON error whose message or field contains one of `keywords`
  "4xx_or_repair"  that, or a 200 valid result whose validation.repairs lists one of `repairs`
  "4xx_or_ok"      that, or any 200 valid result (the input is odd but legal)
  "ok"             a 200 valid result
  "hops_error"     a Hops answer (200) with a non-empty "errors" naming one of `keywords`
The test (tests/reliability/bad_inputs_test.py) sends each and checks it; it also builds the
Draco cases at run time from the server's own Draco output (no Draco encoder in the stdlib).
"""
import gzip
import json
import math
import os
import struct
import sys

# -- base meshes ------------------------------------------------------------------------------


def draco_varint(v):
    """Draco's unsigned varint: 7 bits a byte, low bits first."""
    out = b""
    while True:
        out += bytes([(v & 0x7F) | (0x80 if v > 0x7F else 0)])
        v >>= 7
        if not v:
            return out


def grid(n=8, m=8, z=lambda x, y: 0.0, offset=(0.0, 0.0, 0.0)):
    """Flat (or height-field) n×m grid of the unit square, two triangles per cell."""
    V = [[i / n + offset[0], j / m + offset[1], z(i / n, j / m) + offset[2]] for j in range(m + 1) for i in range(n + 1)]
    F = []
    for j in range(m):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            F += [[a, b, c], [a, c, d]]
    return V, F


def icosphere(subdiv=1):
    t = (1 + 5 ** 0.5) / 2
    V = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
         [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6],
         [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
         [8, 6, 7], [9, 8, 1]]
    V = [[c / math.sqrt(sum(x * x for x in v)) for c in v] for v in V]
    for _ in range(subdiv):
        mid = {}

        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                p = [(V[a][i] + V[b][i]) / 2 for i in range(3)]
                r = math.sqrt(sum(x * x for x in p))
                V.append([x / r for x in p])
                mid[k] = len(V) - 1
            return mid[k]

        G = []
        for a, b, c in F:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            G += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = G
    return V, F


# -- writers ----------------------------------------------------------------------------------


def fmt(x):
    return repr(float(x)) if math.isfinite(x) else ("nan" if math.isnan(x) else ("inf" if x > 0 else "-inf"))


def obj(V, F):
    return ("".join("v %s %s %s\n" % tuple(fmt(c) for c in v) for v in V) +
            "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in F)).encode()


def off(V, F, nv=None, nf=None):
    s = "OFF\n%d %d 0\n" % (len(V) if nv is None else nv, len(F) if nf is None else nf)
    s += "".join("%s %s %s\n" % tuple(fmt(c) for c in v) for v in V)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in F)
    return s.encode()


def ply_ascii(V, F, nv=None, nf=None):
    s = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
         "element face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        len(V) if nv is None else nv, len(F) if nf is None else nf)
    s += "".join("%s %s %s\n" % tuple(fmt(c) for c in v) for v in V)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in F)
    return s.encode()


def ply_binary(V, F, nv=None, nf=None):
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
         "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n") % (
        len(V) if nv is None else nv, len(F) if nf is None else nf)
    b = h.encode()
    b += b"".join(struct.pack("<3f", *v) for v in V)
    b += b"".join(struct.pack("<B", len(f)) + struct.pack("<%di" % len(f), *f) for f in F)
    return b


def stl_binary(V, F, nf=None):
    b = b"binary stl from dupin make_corpus".ljust(80, b" ") + struct.pack("<I", len(F) if nf is None else nf)
    for f in F:
        b += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *V[i]) for i in f) + b"\0\0"
    return b


def stl_ascii(V, F):
    s = "solid t\n"
    for f in F:
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %s %s %s\n" % tuple(fmt(c) for c in V[i]) for i in f)
        s += "  endloop\n endfacet\n"
    return (s + "endsolid t\n").encode()


def jmesh(V, F, params=None):
    return json.dumps({"mesh": {"vertices": V, "faces": F}, "params": params or {"method": "tpi"}}).encode()


# -- cases ------------------------------------------------------------------------------------

CT = {"obj": "model/obj", "off": "model/off", "ply": "model/ply", "stl": "model/stl", "json": "application/json",
      "drc": "application/octet-stream"}

# Pipeline params: TPI is the fast baseline; the geometric cases also run the Dupin method with a
# small target so the whole pipeline sees them.
TPI = "method=tpi"
DUPIN = "method=dupin&target_faces=40"


def cases():
    out = []

    def add(name, body, kind, expect, keywords=(), repairs=(), query=TPI, why="", path="/v1/remesh", headers=None,
            content_type=None):
        out.append({"name": name, "body": body, "path": path, "query": query,
                    "content_type": CT.get(kind, kind) if content_type is None else content_type,
                    "headers": headers or {}, "expect": expect, "keywords": list(keywords), "repairs": list(repairs),
                    "why": why})

    gV, gF = grid()
    sV, sF = icosphere(1)
    nan = float("nan")
    inf = float("inf")

    # NaN / Inf coordinates, in every format that can carry them
    V = [list(v) for v in sV]
    V[3][1] = nan
    add("obj_nan", obj(V, sF), "obj", "4xx", ["nan", "finite", "vertices[3]"], why="NaN coordinate")
    add("off_nan", off(V, sF), "off", "4xx", ["nan", "finite", "vertices[3]"])
    add("ply_ascii_nan", ply_ascii(V, sF), "ply", "4xx", ["nan", "finite", "vertices[3]"])
    add("ply_binary_nan", ply_binary(V, sF), "ply", "4xx", ["nan", "finite", "vertices[3]"])
    add("stl_binary_nan", stl_binary(V, sF), "stl", "4xx", ["nan", "finite", "vert"])
    V = [list(v) for v in sV]
    V[5][2] = inf
    add("obj_inf", obj(V, sF), "obj", "4xx", ["inf", "finite", "vertices[5]"])
    add("ply_binary_inf", ply_binary(V, sF), "ply", "4xx", ["inf", "finite", "vertices[5]"])
    V[5][2] = -inf
    add("off_minus_inf", off(V, sF), "off", "4xx", ["inf", "finite", "vertices[5]"])
    add("json_overflow_1e400",
        json.dumps({"mesh": {"vertices": sV, "faces": sF}, "params": {"method": "tpi"}}).replace("1.0", "1e400", 1).encode(),
        "json", "4xx", ["number", "range", "finite", "overflow", "body", "vertices"])
    add("obj_overflow_1e400", obj(sV, sF) + b"v 1e400 0 0\nf 1 2 %d\n" % (len(sV) + 1), "obj", "4xx",
        ["inf", "finite", "vertices[%d]" % len(sV)], why="literal beyond double range")

    # indices out of range and negative
    F = [list(f) for f in sF]
    F[7][1] = len(sV) + 50
    add("json_index_out_of_range", jmesh(sV, F), "json", "4xx", ["faces[7]", "range", "index"])
    add("obj_index_out_of_range", obj(sV, F), "obj", "4xx", ["faces[7]", "range", "index", "line"])
    add("off_index_out_of_range", off(sV, F), "off", "4xx", ["faces[7]", "range", "index"])
    add("ply_binary_index_out_of_range", ply_binary(sV, F), "ply", "4xx", ["faces[7]", "range", "index"])
    F[7][1] = -1
    add("json_index_negative", jmesh(sV, F), "json", "4xx", ["faces[7]", "negative", "range", "index"])
    add("off_index_negative", off(sV, F), "off", "4xx", ["faces[7]", "negative", "range", "index"])
    add("ply_ascii_index_negative", ply_ascii(sV, F), "ply", "4xx", ["faces[7]", "negative", "range", "index"])
    add("obj_relative_index_before_start", obj(sV, sF) + b"f -1000 1 2\n", "obj", "4xx",
        ["range", "index", "line", "faces["])
    add("obj_index_zero", obj(sV, sF) + b"f 0 1 2\n", "obj", "4xx", ["0", "index", "line"])
    F = [list(f) for f in sF]
    F[2][0] = 2 ** 40
    add("json_index_huge", jmesh(sV, F), "json", "4xx", ["faces[2]", "range", "index", "integer"])
    F[2][0] = 1.5
    add("json_index_fractional", jmesh(sV, F), "json", "4xx", ["faces[2]", "integer", "index"])
    F[2][0] = "x"
    add("json_index_string", jmesh(sV, F), "json", "4xx", ["faces[2]", "integer", "index", "number"])

    # repeated indices in a face
    F = [list(f) for f in gF]
    F[4] = [F[4][0], F[4][0], F[4][1]]
    add("json_repeated_index_triangle", jmesh(gV, F), "json", "4xx_or_repair", ["faces[4]", "repeat"],
        ["collapse_repeated_corner", "drop_degenerate"])
    F = [list(f) for f in gF] + [[0, 1, 1, 9]]
    add("obj_repeated_index_quad", obj(gV, F), "obj", "4xx_or_repair", ["faces[", "repeat"],
        ["collapse_repeated_corner", "drop_degenerate", "drop_duplicate_face"])

    # zero-area and needle triangles
    V = gV + [[0.5, 0.5, 0.3], [0.6, 0.5, 0.3], [0.7, 0.5, 0.3]]
    n = len(gV)
    add("zero_area_triangle_attached", obj(gV, gF + [[0, 1, 2]]), "obj", "4xx_or_repair", ["faces[", "area", "degenerate"],
        ["drop_zero_area", "drop_degenerate"])
    add("zero_area_triangle_separate", obj(V, gF + [[n, n + 1, n + 2]]), "obj", "4xx_or_repair",
        ["faces[", "area", "degenerate"], ["drop_zero_area", "drop_degenerate", "drop_unreferenced"])
    V = [list(v) for v in gV]
    V[40][1] += 1e-9  # squashes the cells around vertex 40 (row 4, col 4) into needles
    V[40][0] = V[41][0] - 1e-7
    add("needle_triangles", obj(V, gF), "obj", "4xx_or_ok", ["faces[", "area", "degenerate", "needle"])
    add("needle_triangles_dupin", obj(V, gF), "obj", "4xx_or_ok", ["faces[", "area", "degenerate", "needle"], query=DUPIN)

    # non-manifold edge and bow-tie vertex
    V = gV + [[0.1875, 0.125, 0.5]]  # a fin on the interior edge (10, 11): three faces on it
    add("nonmanifold_edge", obj(V, gF + [[10, 11, len(gV)]]), "obj", "4xx", ["edge", "manifold"])
    add("json_nonmanifold_edge", jmesh(V, gF + [[11, 10, len(gV)]]), "json", "4xx", ["edge", "manifold"])
    add("nonmanifold_edge_dupin", obj(V, gF + [[10, 11, len(gV)]]), "obj", "4xx", ["edge", "manifold"], query=DUPIN)
    bV = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    bF = [[0, 1, 2], [0, 3, 4]]
    add("bowtie_vertex", obj(bV, bF), "obj", "4xx_or_repair", ["vertex", "vertices[0]", "manifold", "bow"],
        ["split_nonmanifold_vertex"])
    V2, F2 = grid(4, 4)
    V3, F3 = grid(4, 4, offset=(1.0, 1.0, 0.0))  # shares only the corner (1,1,0) with the first
    k = len(V2)
    corner = 24  # (1,1) of the first grid
    idx = [corner if j == 0 else k + j for j in range(len(V3))]
    add("bowtie_two_grids", obj(V2 + V3, F2 + [[idx[a] for a in f] for f in F3]), "obj", "4xx_or_repair",
        ["vertex", "manifold", "bow"], ["split_nonmanifold_vertex", "drop_unreferenced"])

    # flipped orientation patch
    F = [list(f) if i % 16 not in (3, 4, 5) else [f[0], f[2], f[1]] for i, f in enumerate(sF)]
    add("flipped_patch_sphere", obj(sV, F), "obj", "4xx_or_repair", ["orient"], ["flip", "orient_outward"])
    add("inside_out_sphere", obj(sV, [[f[0], f[2], f[1]] for f in sF]), "obj", "4xx_or_repair", ["orient"],
        ["flip", "orient_outward"])
    F = [list(f) if i not in (10, 11, 12, 13) else [f[0], f[2], f[1]] for i, f in enumerate(gF)]
    add("flipped_patch_grid_dupin", obj(gV, F), "obj", "4xx_or_repair", ["orient"], ["flip"], query=DUPIN)

    # isolated vertices
    V = gV + [[5, 5, 5], [nan, 0, 0]]
    add("isolated_vertex", obj(gV + [[5, 5, 5]], gF), "obj", "4xx_or_repair", ["unreferenced", "isolated"],
        ["drop_unreferenced"])
    add("isolated_nan_vertex", obj(V, gF), "obj", "4xx_or_repair", ["nan", "finite", "vertices["],
        ["drop_unreferenced"])

    # several components
    V2, F2 = grid(6, 6, offset=(3, 0, 0))
    add("two_components", obj(gV + V2, gF + [[a + len(gV) for a in f] for f in F2]), "obj", "4xx_or_ok",
        ["component"], query=DUPIN)
    V3, F3 = icosphere(1)
    V3 = [[x + 4 for x in v] for v in V3]
    comps = (gV + V2 + V3, gF + [[a + len(gV) for a in f] for f in F2] + [[a + len(gV) + len(V2) for a in f] for f in F3])
    add("three_components_tpi", obj(*comps), "obj", "4xx_or_ok", ["component"])
    add("three_components_dupin", obj(*comps), "obj", "4xx_or_ok", ["component"], query=DUPIN)

    # flat mesh: zero curvature everywhere
    fV, fF = grid(12, 12)
    add("flat_grid_dupin", obj(fV, fF), "obj", "ok", query=DUPIN)
    add("flat_grid_tpi", obj(fV, fF), "obj", "ok")
    add("flat_grid_hex_size", obj(fV, fF), "obj", "4xx_or_ok", ["hex_size"], query="method=dupin&hex_size=0.2")

    # a single triangle
    tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    add("single_triangle_tpi", obj(*tri), "obj", "4xx_or_ok", ["triangle", "face", "small", "few"])
    add("single_triangle_dupin", obj(*tri), "obj", "4xx_or_ok", ["triangle", "face", "small", "few"], query=DUPIN)
    add("json_single_triangle", jmesh(*tri), "json", "4xx_or_ok", ["triangle", "face", "small", "few"])

    # a mesh with a hole of one triangle
    add("sphere_one_triangle_hole_tpi", obj(sV, sF[1:]), "obj", "4xx_or_ok", ["hole", "boundary"])
    add("sphere_one_triangle_hole_dupin", obj(sV, sF[1:]), "obj", "4xx_or_ok", ["hole", "boundary"], query=DUPIN)

    # duplicated faces
    add("duplicated_face", obj(sV, sF + [sF[5]]), "obj", "4xx_or_repair", ["duplicate", "faces["],
        ["drop_duplicate_face"])
    add("duplicated_face_rotated_flipped", obj(sV, sF + [[sF[5][1], sF[5][0], sF[5][2]]]), "obj", "4xx_or_repair",
        ["duplicate", "faces[", "manifold", "edge"], ["drop_duplicate_face"])
    add("all_faces_twice", obj(gV, gF + gF), "obj", "4xx_or_repair", ["duplicate", "faces["], ["drop_duplicate_face"])

    # huge and tiny coordinates
    for scale, tag in ((1e12, "huge"), (1e-12, "tiny")):
        V = [[c * scale for c in v] for v in sV]
        add(tag + "_sphere_tpi", obj(V, sF), "obj", "ok")
        add(tag + "_sphere_dupin", obj(V, sF), "obj", "ok", query=DUPIN)
        add(tag + "_sphere_json", jmesh(V, sF), "json", "ok")
        add(tag + "_sphere_ply_binary", ply_binary(V, sF), "ply", "ok")
    V = [list(v) for v in gV]
    V[0] = [1e12, 1e12, 1e12]
    # the stray vertex stretches the bounding box so the weld merges the grid: the error names it
    add("huge_outlier_vertex", obj(V, gF), "obj", "4xx", ["vertices[0] at (1e+12"], why="one far outlier vertex")
    V = [[c + 1e12 for c in v] for v in sV]
    add("far_from_origin_sphere", obj(V, sF), "obj", "4xx_or_ok", ["faces[", "area", "degenerate", "weld", "precision"])
    add("denormal_coordinates", obj([[c * 1e-310 for c in v] for v in sV], sF), "obj", "4xx_or_ok",
        ["area", "degenerate", "empty", "zero", "small", "bbox", "size"])
    add("all_vertices_equal", obj([[1, 1, 1]] * len(sV), sF), "obj", "4xx", ["area", "degenerate", "empty", "zero",
                                                                            "nothing", "size", "bbox"])

    # 10-million-face claims with short bodies
    add("off_10M_face_claim", off(sV, sF, nf=10_000_000), "off", "4xx", ["face", "truncat", "missing", "end", "limit",
                                                                          "10000000", "exceed"])
    add("off_10M_vertex_claim", off(sV, sF, nv=10_000_000), "off", "4xx", ["vert", "truncat", "missing", "end", "limit",
                                                                           "10000000", "exceed"])
    add("ply_ascii_10M_face_claim", ply_ascii(sV, sF, nf=10_000_000), "ply", "4xx",
        ["face", "truncat", "missing", "end", "limit", "10000000", "exceed"])
    add("ply_binary_10M_face_claim", ply_binary(sV, sF, nf=10_000_000), "ply", "4xx",
        ["face", "truncat", "missing", "end", "limit", "10000000", "exceed", "short"])
    add("ply_binary_4G_vertex_claim", ply_binary(sV, sF, nv=4_000_000_000), "ply", "4xx",
        ["vert", "truncat", "missing", "end", "limit", "exceed", "short", "count", "large"])
    add("stl_binary_10M_claim", stl_binary(sV, sF, nf=10_000_000), "stl", "4xx",
        ["triangle", "truncat", "missing", "end", "limit", "exceed", "short", "facet", "stl"])
    bigF = [[0, 1, 2]] * 3000
    add("ply_binary_list_count_255", ply_binary(sV, sF)[:-4] + b"\xff" + b"\0" * 8, "ply", "4xx",
        ["face", "truncat", "missing", "end", "short"])
    add("too_many_faces_for_limit", off(sV, bigF), "off", "4xx", ["limit", "exceed", "faces", "duplicate"])
    # Draco (sequential method): the face count is a varint right after the 11-byte header;
    # libdraco would allocate for it before reading anything else.
    def draco_sequential_claim(nf, tail):
        return b"DRACO\x02\x02\x01\x00\x00\x00" + draco_varint(nf) + b"\x03" + b"\0" * tail
    add("draco_900M_face_claim", draco_sequential_claim(900_000_000, 64), "drc", "4xx", ["claims 900000000 faces"])
    add("draco_face_claim_over_limit", draco_sequential_claim(3000, 100), "drc", "4xx", ["over the limit"])
    add("obj_huge_polygon", obj(gV, [list(range(len(gV)))]), "obj", "4xx_or_ok",
        ["face", "polygon", "triangulat", "manifold", "limit"])

    # truncated files
    for tag, data in (("obj", obj(sV, sF)), ("off", off(sV, sF)), ("ply_ascii", ply_ascii(sV, sF)),
                      ("ply_binary", ply_binary(sV, sF)), ("stl_binary", stl_binary(sV, sF)), ("stl_ascii", stl_ascii(sV, sF))):
        kind = tag.split("_")[0]
        cut = data[: int(len(data) * 0.6)]
        # OBJ cut mid-file is still a valid OBJ unless the cut is inside a line: cut mid-"f" line
        if kind == "obj":
            cut = data[: data.rfind(b"f ") + 4]
        add("truncated_" + tag, cut, kind, "4xx_or_ok" if kind == "obj" else "4xx",
            ["truncat", "missing", "end", "line", "short", "expected", "vertex", "face", "cut", "facet", "endloop",
             "endsolid", "index", "fewer"])
        add("truncated_header_" + tag, data[:20], kind, "4xx",
            ["truncat", "missing", "end", "header", "line", "short", "expected", "empty", "stl", "vertex", "face"])
    add("obj_face_with_two_vertices", obj(gV, gF) + b"f 1 2\n", "obj", "4xx", ["face", "line", "vertices", "3"])
    add("obj_garbage_line", obj(gV, gF) + b"v 1 2 banana\n", "obj", "4xx", ["line", "number", "banana", "coordinate"])

    # wrong content types
    add("json_sent_as_obj", jmesh(sV, sF), "obj", "4xx", ["line", "obj", "unknown", "keyword", "empty", "face", "vert",
                                                           "no faces", "syntax"])
    add("obj_sent_as_json", obj(sV, sF), "json", "4xx", ["json", "body", "parse"])
    add("obj_sent_as_ply", obj(sV, sF), "ply", "4xx", ["ply", "header", "magic"])
    add("obj_sent_as_stl", obj(sV, sF), "stl", "4xx", ["stl", "solid", "facet", "short", "triangle"])
    add("obj_sent_as_draco", obj(sV, sF), "drc", "4xx", ["draco", "decode"])
    add("png_content_type", b"\x89PNG\r\n\x1a\n" + b"\0" * 64, "image/png", "4xx", ["content-type", "image/png",
                                                                                       "supported"])
    add("multipart_content_type", b"--x\r\n\r\n--x--\r\n", "multipart/form-data; boundary=x", "4xx",
        ["content-type", "multipart", "supported"])
    add("no_content_type_garbage", bytes(range(256)) * 4, "", "4xx", ["format", "content-type", "recognis", "recogniz",
                                                                       "unknown", "supported", "line", "obj"])
    add("draco_magic_garbage", b"DRACO" + bytes(range(200)), "drc", "4xx", ["draco", "decode"])
    add("gzip_claimed_not_gzip", obj(sV, sF), "obj", "4xx", ["gzip", "body", "compress"],
        headers={"Content-Encoding": "gzip"})
    # a gzip bomb: 64 MiB of zeros in ~64 KB (the test server allows 32 MB once inflated)
    add("gzip_bomb_64M", gzip.compress(b"\0" * (64 << 20), 9), "obj", "4xx", ["decompress", "limit", "exceed"],
        headers={"Content-Encoding": "gzip"})
    # gzip bodies cut short must be named as such, not as the bad OBJ line the shortened text ends
    # in (httplib's own inflater does not notice the missing end; the server's does)
    gz = gzip.compress(obj(sV, sF))
    for cut, tag in ((200, ""), (len(gz) // 2, "_half"), (len(gz) - 4, "_no_size_trailer")):
        add("gzip_truncated" + tag, gz[:cut], "obj", "4xx", ["gzip body cut short"],
            why="gzip stream without its end", headers={"Content-Encoding": "gzip"})
    bad_crc = bytearray(gz)
    bad_crc[-6] ^= 0xFF  # CRC-32 trailer
    add("gzip_bad_checksum", bytes(bad_crc), "obj", "4xx", ["not valid gzip data"],
        headers={"Content-Encoding": "gzip"})
    add("gzip_two_members", gzip.compress(obj(sV, sF)[:40]) + gzip.compress(obj(sV, sF)[40:]), "obj", "ok",
        why="concatenated gzip members are one body (RFC 1952)", headers={"Content-Encoding": "gzip"})
    add("unknown_content_encoding", obj(sV, sF), "obj", "4xx", ["encoding", "br", "supported"],
        headers={"Content-Encoding": "br"})

    # invalid UTF-8
    add("json_invalid_utf8_string", b'{"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}, '
                                    b'"params": {"method": "tp\xff\xfei"}}', "json", "4xx",
        ["utf", "json", "body", "parse", "invalid"])
    add("json_invalid_utf8_key", b'{"mesh\xc3\x28": {}}', "json", "4xx", ["utf", "json", "body", "parse", "invalid"])
    add("json_overlong_utf8", b'{"mesh": {"vertices": [], "faces": []}, "params": {"\xc0\xaf": 1}}', "json", "4xx",
        ["utf", "json", "body", "parse", "invalid"])
    add("obj_invalid_utf8_comment", b"# \xff\xfe\xfd comment\n" + obj(sV, sF), "obj", "4xx_or_ok", ["utf", "line"])
    add("obj_invalid_utf8_in_number", obj(sV, sF).replace(b"v ", b"v \xff", 1), "obj", "4xx",
        ["line", "number", "coordinate", "utf", "vertex"])
    add("query_invalid_utf8", obj(sV, sF), "obj", "4xx", ["method", "params"], query="method=%ff%fe")
    add("query_unknown_param", obj(sV, sF), "obj", "4xx", ["nope", "unknown", "param"], query="method=tpi&nope=1")
    add("query_bad_number", obj(sV, sF), "obj", "4xx", ["target_faces", "number", "integer"],
        query="method=dupin&target_faces=12abc")
    add("query_nan_number", obj(sV, sF), "obj", "4xx", ["hex_size", "number", "finite", "range"],
        query="method=dupin&hex_size=nan")
    add("query_repeated_key", obj(sV, sF), "obj", "4xx", ["method", "more than once"], query="method=tpi&method=dupin")

    # deeply nested JSON
    deep = 100_000
    add("json_nested_arrays_100k", b"[" * deep + b"]" * deep, "json", "4xx", ["json", "body", "object", "mesh", "depth",
                                                                              "nest"])
    add("json_nested_objects_100k", b'{"a":' * deep + b"1" + b"}" * deep, "json", "4xx",
        ["json", "body", "mesh", "depth", "nest"])
    add("json_nested_in_params_100k", b'{"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}, '
                                      b'"params": {"method": ' + b"[" * deep + b"]" * deep + b"}}", "json", "4xx",
        ["method", "params", "depth", "nest", "string"])
    big = 1_000_000  # 2 MB: recursive copies of this overflowed a handler thread's stack
    add("json_nested_in_params_1M", b'{"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}, '
                                    b'"params": {"method": ' + b"[" * big + b"]" * big + b"}}", "json", "4xx",
        ["depth", "nest", "deeper"])
    add("hops_nested_in_values_1M", b'{"pointer": "remesh", "values": [{"ParamName": "Vertices", "InnerTree": ' +
        b"[" * big + b"]" * big + b"}]}", "json", "hops_error", ["depth", "nest", "deeper"], path="/solve", query="")
    add("json_nested_unclosed_100k", b"[" * deep, "json", "4xx", ["json", "body", "parse", "depth", "nest", "end"])
    add("json_nested_in_vertices", b'{"mesh": {"vertices": [[[[[[[[[[0]]]]]]]]]], "faces": []}}', "json", "4xx",
        ["vertices[0]", "vertices", "number", "coordinate"])
    add("hops_nested_100k", b'{"pointer": "remesh", "values": ' + b"[" * deep + b"]" * deep + b"}", "json",
        "hops_error", ["values", "hops", "depth", "nest", "json"], path="/solve", query="")

    # empty body
    add("empty_body_json", b"", "json", "4xx", ["empty", "body", "json"])
    add("empty_body_obj", b"", "obj", "4xx", ["empty", "no faces", "no vertices", "body"])
    add("empty_body_no_content_type", b"", "", "4xx", ["empty", "body", "content-type", "format"])
    add("empty_json_object", b"{}", "json", "4xx", ["mesh"])
    add("json_null", b"null", "json", "4xx", ["mesh", "object", "body"])
    add("json_empty_mesh", jmesh([], []), "json", "4xx", ["empty", "no faces", "vertices", "faces"])
    add("json_mesh_wrong_types", b'{"mesh": {"vertices": "abc", "faces": 7}}', "json", "4xx", ["vertices", "array"])
    add("json_vertex_two_coords", jmesh([[0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]), "json", "4xx", ["vertices[0]"])
    add("json_face_two_indices", jmesh(sV, sF + [[0, 1]]), "json", "4xx", ["faces[%d]" % len(sF)])
    add("json_params_not_object", b'{"mesh": {"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}, "params": 5}',
        "json", "4xx", ["params"])
    add("json_trailing_garbage", jmesh(sV, sF) + b" xyz", "json", "4xx", ["json", "body", "parse"])
    add("json_bad_option_range", jmesh(sV, sF, {"method": "dupin", "target_faces": -5}), "json", "4xx", ["target_faces"])
    add("json_test_hook_disabled", jmesh(sV, sF, {"method": "tpi", "_test_sleep_ms": 1}), "json", "4xx_or_ok",
        ["_test_sleep_ms"])

    # Hops
    add("hops_empty", b"", "json", "hops_error", ["json", "body", "empty", "malformed"], path="/solve", query="")
    add("hops_wrong_pointer", b'{"pointer": "nope", "values": []}', "json", "hops_error", ["pointer", "component"],
        path="/solve", query="")
    add("hops_no_values", b'{"pointer": "remesh"}', "json", "hops_error", ["values", "vertices"], path="/solve", query="")
    add("hops_data_not_json", json.dumps({"pointer": "remesh", "values": [
        {"ParamName": "Vertices", "InnerTree": {"{0}": [{"type": "Rhino.Geometry.Point3d", "data": "{x"}]}},
        {"ParamName": "Faces", "InnerTree": {"{0}": [{"type": "System.Int32", "data": "0"}]}}]}).encode(),
        "json", "hops_error", ["vertices", "data", "point"], path="/solve", query="")
    add("hops_bad_path", json.dumps({"pointer": "remesh", "values": [
        {"ParamName": "Vertices", "InnerTree": {"{0;x}": [{"type": "System.String", "data": "\"1\""}]}}]}).encode(),
        "json", "hops_error", ["{0;x}", "path", "vertices"], path="/solve", query="")
    add("hops_invalid_utf8", b'{"pointer": "remesh\xff", "values": []}', "json", "hops_error",
        ["json", "utf", "malformed", "pointer"], path="/solve", query="")

    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    os.makedirs(d, exist_ok=True)
    manifest = []
    names = set()
    for c in cases():
        assert c["name"] not in names, c["name"]
        names.add(c["name"])
        f = c["name"] + ".body"
        with open(os.path.join(d, f), "wb") as fh:
            fh.write(c.pop("body"))
        c["file"] = f
        manifest.append(c)
    with open(os.path.join(d, "cases.json"), "w") as fh:
        json.dump(manifest, fh, indent=1)
    print("%d cases in %s" % (len(manifest), d))
    return 0


if __name__ == "__main__":
    sys.exit(main())
