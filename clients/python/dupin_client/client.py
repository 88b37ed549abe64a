"""HTTP client for the dupin service: POST /v1/remesh, GET /v1/info, /livez, /readyz.

Standard library only. Retries 502/503 and refused connections with exponential backoff,
waiting at least the server's Retry-After; gzips request bodies above gzip_min_bytes. With
progress=callback, remeshing asks for the server's progress stream (application/x-ndjson) and
calls back with each event: stage starts and ends, fractions inside long stages, and the waits
before a retry."""
import email.utils
import gzip
import http.client
import json
import os
import random
import socket
import time
import urllib.error
import urllib.parse
import urllib.request

from .errors import DupinError
from .obj import read_obj
from .options import as_params, options_from_info
from .result import Result

DEFAULT_SERVER = os.environ.get("DUPIN_SERVER", "http://localhost:8080")

# Raw mesh bodies the server parses itself (POST /v1/remesh with params in the query string).
MEDIA_TYPES = {
    ".obj": "model/obj",
    ".off": "model/off",
    ".ply": "model/ply",
    ".stl": "model/stl",
    ".drc": "application/octet-stream",
    ".json": "application/json",
}

_RETRY_STATUS = (502, 503)
STREAM_TYPE = "application/x-ndjson"


def _retry_after_seconds(value):
    """Retry-After is either delta-seconds or an HTTP date; None when absent or unreadable."""
    if not value:
        return None
    value = value.strip()
    try:
        return max(0.0, float(value))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
        return max(0.0, when.timestamp() - time.time())
    except (TypeError, ValueError, IndexError):
        return None


def _query_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return ",".join(str(int(x)) for x in v)
    return str(v)


class Client:
    """A connection-less client (each call is one stateless request; any replica can answer).

    server:         base URL, default $DUPIN_SERVER or http://localhost:8080
    timeout:        socket timeout in seconds for one attempt (remeshing big meshes takes long)
    retries:        extra attempts on 502/503 or refused connections (0 = no retry)
    backoff:        first wait in seconds; doubles per attempt (with jitter), capped at max_backoff;
                    never shorter than the server's Retry-After
    gzip_min_bytes: request bodies at least this large are sent gzip-compressed (None = never)
    """

    def __init__(self, server=None, timeout=600.0, retries=4, backoff=0.5, max_backoff=30.0,
                 gzip_min_bytes=1 << 20, user_agent="dupin-client-python/0.1"):
        self.server = (server or DEFAULT_SERVER).rstrip("/")
        self.timeout = timeout
        self.retries = retries
        self.backoff = backoff
        self.max_backoff = max_backoff
        self.gzip_min_bytes = gzip_min_bytes
        self.user_agent = user_agent
        self.sleep = time.sleep      # replaceable in tests
        self.last_attempts = 0       # attempts made by the last request
        self.last_waits = []         # seconds waited before each retry of the last request
        self._options_cls = None

    # -- transport ---------------------------------------------------------------------------
    def _url(self, path, query=None):
        url = self.server + path
        if query:
            url += "?" + urllib.parse.urlencode([(k, _query_value(v)) for k, v in query.items()])
        return url

    def _once(self, method, url, body, headers, progress=None):
        req = urllib.request.Request(url, data=body, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                if progress is not None and (resp.headers.get("Content-Type") or "").startswith(STREAM_TYPE):
                    return resp.status, None, self._read_stream(resp, progress)
                return resp.status, resp.headers, resp.read()
        except urllib.error.HTTPError as e:
            data = e.read() if e.fp is not None else b""
            return e.code, e.headers, data

    @staticmethod
    def _read_stream(resp, progress):
        """Calls progress(event) for each line of a progress stream; returns the last line's bytes
        (the result) or raises its error."""
        for line in resp:
            line = line.strip()
            if not line:
                continue
            try:
                event = json.loads(line.decode("utf-8"))
            except ValueError as e:
                raise DupinError("bad_response", "server sent an invalid progress line: {}".format(e), None, 200)
            kind = event.get("event")
            if kind == "result":
                return line
            if kind == "error":
                e = event.get("error", {})
                raise DupinError(e.get("code", "error"), e.get("message", ""), e.get("field"),
                                 int(event.get("status", 500)))
            progress(event)
        raise DupinError("connection", "the progress stream ended without a result", None, 0)

    def request(self, method, path, body=None, content_type=None, accept="application/json",
                query=None, retry=True, progress=None):
        """One logical request with retries. Returns (status, headers, decoded body bytes) for 2xx;
        raises DupinError for every other outcome. With progress=callback the request asks for the
        progress stream: the callback gets each event (a dict) and {"event": "retry", "status",
        "wait", "attempt"} before each retry; the body returned is the stream's result line."""
        if progress is not None:
            accept = STREAM_TYPE + ", " + accept
        headers = {"Accept": accept, "Accept-Encoding": "gzip", "User-Agent": self.user_agent}
        if body is not None:
            if isinstance(body, str):
                body = body.encode("utf-8")
            headers["Content-Type"] = content_type or "application/octet-stream"
            if self.gzip_min_bytes is not None and len(body) >= self.gzip_min_bytes:
                body = gzip.compress(body, compresslevel=5)
                headers["Content-Encoding"] = "gzip"
        url = self._url(path, query)
        attempts = 1 + (self.retries if retry else 0)
        self.last_attempts, self.last_waits = 0, []
        for attempt in range(attempts):
            self.last_attempts = attempt + 1
            wait_hint = None
            try:
                status, rh, data = self._once(method, url, body, headers, progress)
            except urllib.error.URLError as e:
                reason = e.reason
                if isinstance(reason, (socket.timeout, TimeoutError)):
                    raise DupinError("timeout", "no answer from {} within {} s".format(self.server, self.timeout), None, 0)
                if attempt + 1 < attempts and isinstance(reason, ConnectionError):
                    self._wait(attempt, None, progress, 0)
                    continue
                raise DupinError("connection", "cannot reach {}: {}".format(self.server, reason), None, 0)
            except (socket.timeout, TimeoutError):
                raise DupinError("timeout", "no answer from {} within {} s".format(self.server, self.timeout), None, 0)
            except (http.client.RemoteDisconnected, ConnectionError) as e:
                if attempt + 1 < attempts:
                    self._wait(attempt, None, progress, 0)
                    continue
                raise DupinError("connection", "connection to {} lost: {}".format(self.server, e), None, 0)
            if rh is not None and (rh.get("Content-Encoding") or "").lower() == "gzip":
                data = gzip.decompress(data)
            if 200 <= status < 300:
                return status, rh, data
            if status in _RETRY_STATUS and attempt + 1 < attempts:
                wait_hint = _retry_after_seconds(rh.get("Retry-After") if rh is not None else None)
                self._wait(attempt, wait_hint, progress, status)
                continue
            raise self._error(status, data)
        raise DupinError("connection", "no attempt made", None, 0)  # unreachable

    def _wait(self, attempt, retry_after, progress=None, status=0):
        delay = min(self.max_backoff, self.backoff * (2 ** attempt)) * (0.5 + random.random() / 2)
        if retry_after is not None:
            delay = max(delay, min(retry_after, self.max_backoff))
        self.last_waits.append(delay)
        if progress is not None:
            progress({"event": "retry", "status": status, "wait": delay, "attempt": attempt + 1})
        self.sleep(delay)

    @staticmethod
    def _error(status, data):
        try:
            e = json.loads(data.decode("utf-8"))["error"]
            return DupinError(e.get("code", "error"), e.get("message", ""), e.get("field"), status)
        except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError):
            text = data.decode("utf-8", "replace").strip()[:300]
            return DupinError("http_error", text or "HTTP {}".format(status), None, status)

    def _json(self, method, path, **kw):
        _, _, data = self.request(method, path, **kw)
        try:
            out = json.loads(data.decode("utf-8"))
        except ValueError as e:
            raise DupinError("bad_response", "server answered invalid JSON: {}".format(e), None, 200)
        if kw.get("progress") is not None and isinstance(out, dict):
            out.pop("event", None)  # the stream's last line is the result with "event": "result"
        return out

    # -- API -----------------------------------------------------------------------------------
    def info(self):
        """GET /v1/info: version, limits and the parameter table."""
        return self._json("GET", "/v1/info")

    def options_class(self):
        """Dataclass of the server's parameters (built once from /v1/info)."""
        if self._options_cls is None:
            self._options_cls = options_from_info(self.info())
        return self._options_cls

    def health(self):
        """{"live": bool, "ready": bool} from /livez and /readyz (no retries)."""
        out = {}
        for key, path in (("live", "/livez"), ("ready", "/readyz")):
            try:
                self.request("GET", path, accept="*/*", retry=False)
                out[key] = True
            except DupinError as e:
                out[key] = False
                out[key + "_error"] = str(e)
        return out

    def remesh(self, vertices, faces, options=None, progress=None, **params):
        """Remeshes a polygon mesh given as vertex and face lists (0-based). Keyword params are
        the server's parameters (hex_size=0.15, method="tpi", ...). Returns a Result.
        progress: callback(event dict) for the server's progress events while it works, e.g.
        {"event": "stage", "stage": "field", "status": "start"}, {"event": "progress", "stage":
        "planarize", "fraction": 0.4}, {"event": "queued"}, and {"event": "retry", ...}."""
        body = {"mesh": {"vertices": [list(map(float, v)) for v in vertices],
                         "faces": [list(map(int, f)) for f in faces]},
                "params": as_params(options, params)}
        data = json.dumps(body, separators=(",", ":"))
        return Result(self._json("POST", "/v1/remesh", body=data, content_type="application/json",
                                 progress=progress))

    def remesh_obj(self, path, options=None, accept="json", progress=None, **params):
        """Remeshes a mesh file (OBJ; also OFF/PLY/STL/Draco by extension), sent as-is with the
        parameters in the query string. accept="json" returns a Result, accept="obj" the OBJ text.
        progress: as for remesh (JSON answers only)."""
        ext = os.path.splitext(path)[1].lower()
        ctype = MEDIA_TYPES.get(ext)
        if ctype is None:
            raise DupinError("unsupported_media_type", "unknown mesh file extension '{}'".format(ext), "path", 0)
        with open(path, "rb") as f:
            body = f.read()
        if ext == ".json":  # a bare {"vertices", "faces"} file: wrap it in a request
            mesh = json.loads(body.decode("utf-8"))
            return self.remesh(mesh["vertices"], mesh["faces"], options, progress, **params)
        query = as_params(options, params)
        if accept == "obj":
            _, _, data = self.request("POST", "/v1/remesh", body=body, content_type=ctype,
                                      accept="model/obj", query=query)
            return data.decode("utf-8")
        return Result(self._json("POST", "/v1/remesh", body=body, content_type=ctype, query=query,
                                 progress=progress))

    def cut_sheets(self, vertices, faces, fmt="svg", options=None, **params):
        """The fabrication stage's cut sheets for a remesh of (vertices, faces): every panel's flat
        outline with its id, as SVG or DXF R12 text (fmt "svg" or "dxf"). Parameters as for
        remesh (sheet_width, joint_width, ...)."""
        accept = {"svg": "image/svg+xml", "dxf": "application/dxf"}.get(fmt)
        if accept is None:
            raise DupinError("invalid_option", "cut sheets are svg or dxf (got {!r})".format(fmt), "fmt", 0)
        body = {"mesh": {"vertices": [list(map(float, v)) for v in vertices],
                         "faces": [list(map(int, f)) for f in faces]},
                "params": as_params(options, params)}
        _, _, data = self.request("POST", "/v1/remesh", body=json.dumps(body, separators=(",", ":")),
                                  content_type="application/json", accept=accept)
        return data.decode("utf-8")

    def cut_sheets_file(self, path, fmt="svg", options=None, **params):
        """cut_sheets for a mesh file (OBJ, OFF, PLY, STL, Draco), sent as-is with the parameters
        in the query string."""
        accept = {"svg": "image/svg+xml", "dxf": "application/dxf"}.get(fmt)
        ctype = MEDIA_TYPES.get(os.path.splitext(path)[1].lower())
        if accept is None or ctype is None or ctype == "application/json":
            raise DupinError("invalid_option", "cut sheets are svg or dxf, of an OBJ/OFF/PLY/STL/DRC file", "fmt", 0)
        with open(path, "rb") as f:
            body = f.read()
        _, _, data = self.request("POST", "/v1/remesh", body=body, content_type=ctype, accept=accept,
                                  query=as_params(options, params))
        return data.decode("utf-8")

    def remesh_obj_via_json(self, path, options=None, progress=None, **params):
        """Reads the OBJ locally and sends JSON (useful when a proxy rejects model/obj)."""
        v, f = read_obj(path)
        return self.remesh(v, f, options, progress, **params)


_default = None


def _client(server):
    global _default
    if server is not None:
        return Client(server)
    if _default is None:
        _default = Client()
    return _default


def remesh(vertices, faces, server=None, **params):
    """Module-level remesh against $DUPIN_SERVER (or server=)."""
    return _client(server).remesh(vertices, faces, **params)


def remesh_obj(path, server=None, **params):
    return _client(server).remesh_obj(path, **params)


def info(server=None):
    return _client(server).info()


def health(server=None):
    return _client(server).health()
