"""dupin_client: a standard-library-only client for the dupin PHex remeshing service.

Runs in Rhino 8's Python 3 script editor and on any CPython >= 3.9 with nothing installed.

    from dupin_client import Client
    c = Client("http://localhost:8080")
    r = c.remesh_obj("roof.obj", hex_size=0.15)
    print(r.num_faces, r.max_planarity)
    r.write_obj("roof_phex.obj")
"""
from .errors import DupinError
from .obj import read_obj, write_obj, obj_text
from .options import Options, options_from_info
from .result import Result
from .client import Client, DEFAULT_SERVER, remesh, remesh_obj, info, health

__all__ = [
    "Client", "DEFAULT_SERVER", "DupinError", "Options", "Result",
    "options_from_info", "read_obj", "write_obj", "obj_text",
    "remesh", "remesh_obj", "info", "health",
]
__version__ = "0.1.0"
