"""Minimal Wavefront OBJ reading and writing (polygons of any degree; v and f records only)."""
import io


def read_obj(path_or_text, is_text=False):
    """Returns (vertices, faces): [[x, y, z], ...] and [[i, j, k, ...], ...] with 0-based indices.

    Accepts "f 1/2/3 ..." and negative (relative) indices; ignores every other record."""
    if is_text:
        lines = io.StringIO(path_or_text)
    else:
        lines = open(path_or_text, "r", encoding="utf-8", errors="replace")
    vertices, faces = [], []
    try:
        for n, line in enumerate(lines, 1):
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                if len(parts) < 4:
                    raise ValueError("OBJ line {}: vertex needs 3 coordinates".format(n))
                vertices.append([float(parts[1]), float(parts[2]), float(parts[3])])
            elif parts[0] == "f":
                face = []
                for p in parts[1:]:
                    i = int(p.split("/")[0])
                    face.append(i - 1 if i > 0 else len(vertices) + i)
                faces.append(face)
    finally:
        if not is_text:
            lines.close()
    return vertices, faces


def obj_text(vertices, faces, comment=None):
    """OBJ text for a polygon mesh (0-based face indices in, 1-based out)."""
    out = []
    if comment:
        for c in str(comment).splitlines():
            out.append("# " + c)
    out.extend("v {!r} {!r} {!r}".format(float(v[0]), float(v[1]), float(v[2])) for v in vertices)
    out.extend("f " + " ".join(str(int(i) + 1) for i in f) for f in faces)
    return "\n".join(out) + "\n"


def write_obj(result_or_vertices, path, faces=None, comment=None):
    """Writes a Result (or vertices + faces) as OBJ. Returns the path."""
    if faces is None:
        r = result_or_vertices
        vertices, faces = r.vertices, r.faces
        if comment is None and getattr(r, "statistics", None) is not None:
            comment = "dupin PHex mesh: {} faces, max planarity {:.4g} %".format(
                len(faces), r.max_planarity)
    else:
        vertices = result_or_vertices
    with open(path, "w", encoding="utf-8") as f:
        f.write(obj_text(vertices, faces, comment))
    return path
