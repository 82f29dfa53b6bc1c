"""A review server on a free port for one built shot, run in a thread for the test's length."""
from __future__ import annotations

import threading

import pytest

from pipeline.review.server import make_server


@pytest.fixture
def serve(tmp_path, monkeypatch):
    """Return ``serve(shot) -> base URL`` of a review server for ``shot``; stopped after the test.

    GLBs go to a cache under ``tmp_path``, not the user's ``~/.cache``.
    """
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    servers = []

    def start(shot) -> str:
        server = make_server(shot, port=0)
        threading.Thread(target=server.serve_forever, daemon=True).start()
        servers.append(server)
        return f"http://127.0.0.1:{server.server_address[1]}"
    yield start
    for server in servers:
        server.shutdown()
        server.server_close()
