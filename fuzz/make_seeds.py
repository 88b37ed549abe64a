#!/usr/bin/env python3
"""Seed corpora for the libFuzzer targets, made from generated meshes (the writers of
tests/bad_inputs/make_corpus.py) plus the bad-input corpus itself. Python stdlib only.

usage: make_seeds.py OUT_DIR    → OUT_DIR/<target>/seed_*
"""
import json
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "bad_inputs"))
import make_corpus as mc  # noqa: E402


def write(d, name, data):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def pipeline_seed(flags, V, F):
    """fuzz_pipeline layout: flags, #V, int8 xyz ×16, triangles as index bytes."""
    V = V[:64]
    b = bytes([flags, len(V) - 1])
    for v in V:
        b += struct.pack("3b", *[max(-128, min(127, int(round(c * 16)))) for c in v])
    for f in F[:200]:
        if all(i < len(V) for i in f):
            b += bytes(f)
    return b


def main():
    out = sys.argv[1]
    meshes = {"grid": mc.grid(4, 4), "sphere": mc.icosphere(1), "tri": ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
              "wavy": mc.grid(5, 5, z=lambda x, y: 0.3 * x * y), "ico": mc.icosphere(0)}
    fmt_byte = {"obj": 0, "off": 1, "ply": 2, "stl": 3}
    for name, (V, F) in meshes.items():
        r = os.path.join(out, "fuzz_mesh_readers")
        write(r, name + ".obj", bytes([0]) + mc.obj(V, F))
        write(r, name + ".off", bytes([1]) + mc.off(V, F))
        write(r, name + ".plya", bytes([2]) + mc.ply_ascii(V, F))
        write(r, name + ".plyb", bytes([2]) + mc.ply_binary(V, F))
        write(r, name + ".stlb", bytes([3]) + mc.stl_binary(V, F))
        write(r, name + ".stla", bytes([3]) + mc.stl_ascii(V, F))
        write(r, name + ".sniff", bytes([4]) + mc.off(V, F))
        write(os.path.join(out, "fuzz_json_request"), name + ".json", mc.jmesh(V, F, {"method": "dupin", "target_faces": 20}))
        write(os.path.join(out, "fuzz_json_request"), name + ".bare.json", json.dumps({"vertices": V, "faces": F}).encode())
        hv = [{"type": "Rhino.Geometry.Point3d", "data": json.dumps({"X": v[0], "Y": v[1], "Z": v[2]})} for v in V]
        hf = {"{%d}" % i: [{"type": "System.Int32", "data": str(k)} for k in f] for i, f in enumerate(F)}
        hops = {"pointer": "http://localhost:8080/remesh", "values": [
            {"ParamName": "Vertices", "InnerTree": {"{0}": hv}}, {"ParamName": "Faces", "InnerTree": hf},
            {"ParamName": "HexSize", "InnerTree": {"{0}": [{"type": "System.Double", "data": "0.5"}]}}]}
        write(os.path.join(out, "fuzz_hops"), name + ".json", json.dumps(hops).encode())
        write(os.path.join(out, "fuzz_json_stream"), name + ".json", json.dumps({"vertices": V, "faces": F}).encode())
        write(os.path.join(out, "fuzz_json_stream"), name + ".req.json", mc.jmesh(V, F, {"method": "tpi"}))
        write(os.path.join(out, "fuzz_hops_data"), name + ".point", json.dumps({"X": V[0][0], "Y": V[0][1], "Z": V[0][2]}).encode())
        for flags in (0, 1, 64 | 6):
            write(os.path.join(out, "fuzz_pipeline"), "%s_%d" % (name, flags), pipeline_seed(flags, V, F))
    write(os.path.join(out, "fuzz_json_request"), "query", b"method=dupin\ntarget_faces=30\nfixed_vertices=1,2,3\ntimeout_s=5")
    for k, v in {"number": b"1.5", "int": b"3", "text": b"dupin", "quoted": b'"tpi"', "bool": b"true", "nested": b"[[[1]]]",
                 "deep": b"[" * 70 + b"]" * 70, "object": b'{"X": 1, "Y": [2], "Z": {"a": null}}'}.items():
        write(os.path.join(out, "fuzz_hops_data"), k, v)
    for k, v in {"dup_keys": b'{"vertices": [[0,0,0]], "vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,2]]}',
                 "bad_elements": b'{"vertices": [[0,0,0],[1,"x",0]], "faces": [[0,1.5,2],[0,[1],2]]}',
                 "big_index": b'{"vertices": [[0,0,0],[1,0,0],[0,1,0]], "faces": [[0,1,4294967296]]}'}.items():
        write(os.path.join(out, "fuzz_json_stream"), k, v)
    # the bad-input corpus (its request bodies) seeds the readers and the JSON parser too
    for c in mc.cases():
        b = c["body"]
        if len(b) > 64 << 10:
            continue
        if c["content_type"] == "application/json":
            write(os.path.join(out, "fuzz_hops" if c["path"] == "/solve" else "fuzz_json_request"), c["name"], b)
        elif c["content_type"] in mc.CT.values():
            k = [k for k, v in mc.CT.items() if v == c["content_type"]][0]
            if k in fmt_byte:
                write(os.path.join(out, "fuzz_mesh_readers"), c["name"], bytes([fmt_byte[k]]) + b)
            elif k == "drc":
                write(os.path.join(out, "fuzz_draco"), c["name"], b)
    write(os.path.join(out, "fuzz_draco"), "magic", b"DRACO\x02\x02\x01\x01\x00\x00")
    for t in sorted(os.listdir(out)):
        print("%-20s %d seeds" % (t, len(os.listdir(os.path.join(out, t)))))


if __name__ == "__main__":
    main()
