"""A stand-in for the few RhinoCommon / System calls clients/grasshopper/dupin_gh.py uses, so that
its logic runs (and is tested) outside Rhino. install() puts Rhino (with RhinoDoc),
Rhino.Geometry, System and System.Drawing into sys.modules. Only the members the script calls
exist: a new call fails loudly."""
import sys
import types


class Point3d:
    def __init__(self, x, y, z):
        self.X, self.Y, self.Z = float(x), float(y), float(z)

    def __eq__(self, o):
        return (self.X, self.Y, self.Z) == (o.X, o.Y, o.Z)


class Vector3d(Point3d):
    """Rhino.Geometry.Vector3d: only X, Y, Z."""


class PolylineCurve:
    def __init__(self, points):
        self.points = list(points)

    @property
    def IsClosed(self):
        return len(self.points) > 3 and self.points[0] == self.points[-1]

    @property
    def PointCount(self):
        return len(self.points)

    def TryGetPolyline(self):
        """Python 3 in Rhino 8 returns the out parameter with the flag: (True, Polyline)."""
        return True, list(self.points)

    def IsPlanar(self, tolerance):
        """Every point within tolerance of one plane: here the centroid's with the Newell normal
        (Rhino fits its own plane; a face flat to the tolerance passes either way)."""
        pts = [(p.X, p.Y, p.Z) for p in (self.points[:-1] if self.IsClosed else self.points)]
        n = [0.0, 0.0, 0.0]
        for i, a in enumerate(pts):
            b = pts[(i + 1) % len(pts)]
            n[0] += (a[1] - b[1]) * (a[2] + b[2])
            n[1] += (a[2] - b[2]) * (a[0] + b[0])
            n[2] += (a[0] - b[0]) * (a[1] + b[1])
        length = sum(x * x for x in n) ** 0.5
        if length == 0:
            return True  # collinear points lie in many planes
        c = [sum(p[k] for p in pts) / len(pts) for k in range(3)]
        return all(abs(sum((p[k] - c[k]) * n[k] for k in range(3))) / length <= tolerance for p in pts)


class NurbsCurve:
    """A smooth curve, here p(t) for t in [0, 1] given as a function (Rhino builds it from control
    points): only DivideByCount, PointAt and IsClosed."""

    def __init__(self, f):
        self.f = f

    @property
    def IsClosed(self):
        return sum((a - b) ** 2 for a, b in zip(self.f(0.0), self.f(1.0))) < 1e-24

    def DivideByCount(self, count, include_ends):
        ts = [i / count for i in range(count + 1)]
        if self.IsClosed:
            ts = ts[:-1]  # Rhino's division of a closed curve does not repeat the start
        return ts if include_ends else ts[1:-1]

    def PointAt(self, t):
        return Point3d(*self.f(t))


class MeshFace:
    def __init__(self, a, b, c, d=None):
        self.A, self.B, self.C = a, b, c
        self.D = c if d is None else d

    @property
    def IsQuad(self):
        return self.C != self.D


class _Vertices(list):
    def Add(self, x, y, z):
        self.append(Point3d(x, y, z))
        return len(self) - 1


class _Faces(list):
    def AddFace(self, a, b, c, d=None):
        self.append(MeshFace(a, b, c, d))
        return len(self) - 1


class _Ngons(list):
    def AddNgon(self, ngon):
        self.append(ngon)
        return len(self) - 1


class MeshNgon:
    def __init__(self, vertex_indices, face_indices):
        self.vertices, self.faces = list(vertex_indices), list(face_indices)

    @staticmethod
    def Create(vertex_indices, face_indices):
        return MeshNgon(vertex_indices, face_indices)


class _Normals:
    def __init__(self):
        self.computed = False

    def ComputeNormals(self):
        self.computed = True
        return True


class _VertexColors(list):
    def __init__(self, mesh):
        super().__init__()
        self.mesh = mesh

    def CreateMonotoneMesh(self, color):
        self[:] = [color] * len(self.mesh.Vertices)
        return True


class Mesh:
    def __init__(self):
        self.Vertices = _Vertices()
        self.Faces = _Faces()
        self.Ngons = _Ngons()
        self.Normals = _Normals()
        self.VertexColors = _VertexColors(self)


class Color:
    def __init__(self, a, r, g, b):
        self.A, self.R, self.G, self.B = a, r, g, b

    @staticmethod
    def FromArgb(a, r, g, b):
        for c in (a, r, g, b):
            if not (isinstance(c, int) and 0 <= c <= 255):
                raise ValueError("Color.FromArgb: component {} out of 0..255".format(c))
        return Color(a, r, g, b)


class RhinoDoc:
    """Rhino.RhinoDoc: ActiveDoc is None (no document) unless a test sets one, e.g.
    RhinoDoc.ActiveDoc = RhinoDoc(0.001)."""
    ActiveDoc = None

    def __init__(self, model_absolute_tolerance):
        self.ModelAbsoluteTolerance = model_absolute_tolerance


def install():
    rhino = types.ModuleType("Rhino")
    rhino.RhinoDoc = RhinoDoc
    geometry = types.ModuleType("Rhino.Geometry")
    for cls in (Point3d, Vector3d, PolylineCurve, NurbsCurve, Mesh, MeshNgon, MeshFace):
        setattr(geometry, cls.__name__, cls)
    rhino.Geometry = geometry
    system = types.ModuleType("System")
    drawing = types.ModuleType("System.Drawing")
    drawing.Color = Color
    system.Drawing = drawing
    sys.modules.update({"Rhino": rhino, "Rhino.Geometry": geometry, "System": system, "System.Drawing": drawing})
    return geometry
