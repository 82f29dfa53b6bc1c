"""The review page's HTTP server: the page, three.js, the shot's files and a JSON API.

Routes (GET only):

- ``/``, ``/page.js``: the page (package data beside this module).
- ``/vendor/three/<path>``: three.js from ``.node/node_modules/three`` (``make setup``).
- ``/api/layers``: the layer stack, strongest first (``crafter-stage layers --json`` rows).
- ``/api/orders?muted=a.usda,b.usda``: orders, repairs and plot sentences of the stage with
  those layers muted.
- ``/api/metrics``: ``crafter-stage check --json`` of the whole shot.
- ``/api/timeline?muted=...``: the metrics frame by frame and per order, worst frames marked.
- ``/api/changes?muted=...``: what that muting changes, and what each muted layer did.
- ``/api/renders``: the MP4 and contact sheet of the render root, if rendered.
- ``/api/glb?muted=...``: a GLB of that layer state (cached by the layers' hashes).
- ``/api/render?frame=N&muted=...``: a PNG of that frame at the preview preset, live camera
  (rendered once per layer state and frame).
- ``/files/shot/<path>``, ``/files/render/<path>``: files under the shot's folder or the
  render root; anything resolving outside them is 404.

Errors in the API answer ``{"error": "one line"}`` (409 for a shot that cannot be reviewed as
asked, 500 for a bug) so that the page shows a message, never a stack trace.
"""
from __future__ import annotations

import json
import mimetypes
import sys
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, unquote, urlsplit

from pipeline.errors import CrafterError, ReviewError
from pipeline.review.state import ShotState

PAGE_DIR = Path(__file__).resolve().parent
THREE_DIR = Path(__file__).resolve().parents[2] / ".node" / "node_modules" / "three"
PAGES = {"/": "page.html", "/page.js": "page.js"}
mimetypes.add_type("text/javascript", ".js")
mimetypes.add_type("model/gltf-binary", ".glb")


def inside(root: Path, relative: str) -> Path | None:
    """Return ``root/relative`` if it is a file that resolves under ``root``, else None."""
    root = root.resolve()
    path = (root / unquote(relative)).resolve()
    return path if path.is_relative_to(root) and path.is_file() else None


class ReviewHandler(BaseHTTPRequestHandler):
    """Answers one request from the server's :class:`ShotState` (``self.server.state``)."""

    server_version = "crafter-stage-review"

    def log_message(self, format, *args) -> None:
        if self.server.verbose:
            super().log_message(format, *args)

    def do_GET(self) -> None:
        url = urlsplit(self.path)
        query = parse_qs(url.query)
        muted = [name for value in query.get("muted", []) for name in value.split(",") if name]
        state: ShotState = self.server.state
        api = {"/api/layers": lambda: {"shot": str(state.shot.path), "layers": state.layers()},
               "/api/orders": lambda: state.orders(muted),
               "/api/metrics": state.metrics,
               "/api/timeline": lambda: state.timeline(muted),
               "/api/changes": lambda: state.changes(muted),
               "/api/renders": state.renders}
        try:
            if url.path in PAGES:
                self._send_file(PAGE_DIR / PAGES[url.path])
            elif url.path in api:
                self._send_json(HTTPStatus.OK, api[url.path]())
            elif url.path == "/api/glb":
                self._send_file(state.glb(muted))
            elif url.path == "/api/render":
                self._send_file(state.still(muted, _frame(query)))
            else:
                self._send_file(self._static(url.path))
        except CrafterError as error:
            self._send_json(HTTPStatus.CONFLICT, {"error": str(error)})
        except (BrokenPipeError, ConnectionResetError):
            pass
        except Exception as error:  # a bug: one line to the page, the trace to the terminal
            print(f"review: {self.path}: {type(error).__name__}: {error}", file=sys.stderr)
            self._send_json(HTTPStatus.INTERNAL_SERVER_ERROR, {"error": f"{type(error).__name__}: {error}"})

    def _static(self, path: str) -> Path | None:
        state: ShotState = self.server.state
        roots = {"/vendor/three/": THREE_DIR, "/files/shot/": state.shot.path.parent,
                 "/files/render/": Path(state.renders()["root"])}
        for prefix, root in roots.items():
            if path.startswith(prefix):
                return inside(root, path[len(prefix):])
        return None

    def _send_file(self, path: Path | None) -> None:
        if path is None:
            self._send_json(HTTPStatus.NOT_FOUND, {"error": f"not found: {self.path}"})
            return
        body = path.read_bytes()
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", mimetypes.guess_type(path.name)[0] or "application/octet-stream")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-cache")
        self.end_headers()
        self.wfile.write(body)

    def _send_json(self, status: HTTPStatus, document) -> None:
        body = json.dumps(document).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)


def _frame(query: dict) -> float:
    """Return the ``frame`` query parameter as a number, or raise ReviewError."""
    try:
        return float(query["frame"][0])
    except (KeyError, IndexError, ValueError):
        raise ReviewError("/api/render needs ?frame=N (a frame number of the shot)") from None


def make_server(shot_path: Path, host: str = "127.0.0.1", port: int = 8765,
                verbose: bool = False) -> ThreadingHTTPServer:
    """Return a bound (not yet serving) review server for one shot; port 0 picks a free port."""
    server = ThreadingHTTPServer((host, port), ReviewHandler)
    server.state = ShotState(Path(shot_path))
    server.verbose = verbose
    return server
