"""The review server's routes against a real built shot: JSON API, muting, files, errors."""
from __future__ import annotations

import http.client
import json
import os
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from urllib.parse import urlsplit

from pipeline.cli import main


def get_json(url: str) -> tuple[int, dict]:
    try:
        with urllib.request.urlopen(url, timeout=120) as response:
            return response.status, json.loads(response.read())
    except urllib.error.HTTPError as error:
        return error.code, json.loads(error.read())


def raw_status(base: str, path: str) -> int:
    """Return the status of GET ``path`` sent as is (urllib would not send ``..`` unnormalised)."""
    connection = http.client.HTTPConnection(urlsplit(base).netloc, timeout=30)
    connection.request("GET", path)
    return connection.getresponse().status


def test_layer_stack_strongest_first_with_build_log(paper_shot, serve):
    status, document = get_json(serve(paper_shot) + "/api/layers")
    assert status == 200
    names = [row["name"] for row in document["layers"]]
    assert {"collision.usda", "sync.usda", "orders.usda", "scene.usda"} <= set(names)
    assert names.index("collision.usda") < names.index("motion.usda") < names.index("orders.usda")
    for row in document["layers"]:
        assert len(row["inputs_hash"]) == 64 and row["status"] in ("built", "skipped")
        assert row["seconds"] is None or row["seconds"] >= 0


def test_orders_change_when_collision_is_muted_and_the_shot_is_untouched(paper_shot, serve):
    base = serve(paper_shot)
    before = paper_shot.read_bytes()
    status, full = get_json(base + "/api/orders")
    assert status == 200
    assert full["plot"] and full["fps"] == 30 and full["frames"][1] > 0
    hug = [row for row in full["characters"]["Amy"] if row["kind"] == "interact"]
    assert hug and hug[0]["role"] == "mutual" and hug[0]["action"] == "hug" and "hug" in hug[0]["line"]
    linked = {tuple(pair) for sentence in full["sentences"] for pair in sentence["orders"]}
    assert ("Amy", full["characters"]["Amy"].index(hug[0])) in linked
    frames = lambda doc: {(name, i): (row["startFrame"], row["endFrame"])  # noqa: E731
                          for name, rows in doc["characters"].items() for i, row in enumerate(rows)}
    layers = {row["layer"] for row in full["layer_frames"]}
    assert {"sync", "collision", "camera"} <= layers
    status, muted = get_json(base + "/api/orders?muted=collision.usda,sync.usda")
    assert status == 200 and muted["muted"] == ["collision.usda", "sync.usda"]
    assert {row["layer"] for row in muted["layer_frames"]} == layers - {"sync", "collision"}
    status, unanimated = get_json(base + "/api/orders?muted=hands.usda,feet.usda,collision.usda,sync.usda,motion.usda")
    assert frames(unanimated) != frames(full)
    assert paper_shot.read_bytes() == before


def test_unknown_layer_and_never_built_shot_give_one_line_errors(paper_shot, serve, tmp_path):
    status, document = get_json(serve(paper_shot) + "/api/orders?muted=nope.usda")
    assert status == 409 and "no layer nope.usda" in document["error"]
    fresh = tmp_path / "fresh" / "shot.usda"
    assert main(["new", str(fresh), "--scene", "living_room", "--plot", "Jack walks to the window.",
                 "--cast", "Jack:male"]) == 0
    base = serve(fresh)
    status, document = get_json(base + "/api/layers")
    assert status == 409 and "crafter-stage build" in document["error"] and "\n" not in document["error"]
    with urllib.request.urlopen(base + "/", timeout=30) as response:
        assert b'id="error"' in response.read()


def test_serves_only_files_under_the_shot_folder_and_the_render_root(paper_shot, serve):
    base = serve(paper_shot)
    assert raw_status(base, f"/files/shot/{paper_shot.name}") == 200
    for path in ("/files/shot/../../etc/passwd", "/files/shot/..%2f..%2f..%2fetc%2fpasswd",
                 "/files/render/../../../../etc/passwd", "/files/shot//etc/passwd", "/etc/passwd",
                 "/vendor/three/../../../../etc/passwd"):
        assert raw_status(base, path) == 404, path
    status, renders = get_json(base + "/api/renders")
    assert status == 200 and "mp4" not in renders and renders["root"]


def test_cli_binds_localhost_and_stops_cleanly_on_ctrl_c(paper_shot):
    environment = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    # Started with SIGINT ignored, as a shell starts a background job: Ctrl-C must still stop it.
    process = subprocess.Popen([sys.executable, "-m", "pipeline.cli", "review", str(paper_shot), "--port", "0"],
                               stderr=subprocess.PIPE, text=True, env=environment,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        line = process.stderr.readline()
        assert "http://127.0.0.1:" in line, line
        url = line.split(" at ")[1].split()[0]
        with urllib.request.urlopen(url, timeout=30) as response:
            assert response.status == 200
        time.sleep(0.2)
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=20) == 0
        assert "review stopped" in process.stderr.read()
    finally:
        if process.poll() is None:
            process.kill()


def test_glb_cache_key_follows_the_layer_state(paper_shot, tmp_path, monkeypatch):
    from pipeline.review.state import ShotState, cache_root

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    state = ShotState(paper_shot)
    full = state.state_hash([])
    assert state.state_hash([]) == full and len(full) == 64
    assert len({full, state.state_hash(["collision.usda"]), state.state_hash(["sync.usda"])}) == 3
    assert cache_root() == tmp_path / "crafter-stage" / "review"
