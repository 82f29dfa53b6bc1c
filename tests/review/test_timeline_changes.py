"""Review's metric timeline and its list of what muting changes, on the real paper shot."""
from __future__ import annotations

import numpy as np
from pxr import Sdf, Usd

from pipeline.review.state import ShotState
from tests.conftest import copy_shot
from tests.review.test_server import get_json


def test_timeline_is_the_shot_metrics_frame_by_frame(paper_shot, serve):
    status, check = get_json(serve(paper_shot) + "/api/metrics")
    status, timeline = get_json(serve(paper_shot) + "/api/timeline")
    assert status == 200
    for name, figures in check["per_character"].items():
        series = timeline["series"][name]
        assert len(series["FP"]) == figures["frames"]
        assert np.isclose(np.mean(series["FP"]), figures["FP"], atol=1e-6)
        assert np.isclose(np.mean(series["HSP"]), figures["HSP"], atol=1e-6)
        assert np.isclose(np.mean(series["FS"][1:]), figures["FS"], rtol=1e-3, atol=1e-9)
        worst_fp = timeline["worst"][name]["FP"]
        assert np.isclose(worst_fp["value"], max(series["FP"]), rtol=1e-4)
    hug = [(name, index) for name, rows in timeline["orders"].items() for index, figures in enumerate(rows)
           if "HHP_max" in figures]
    assert {name for name, _ in hug} == {"Amy", "Jack"}  # the interaction orders, both sides


def test_a_sunken_foot_is_the_worst_frame(paper_shot, tmp_path):
    """A user layer that sinks Jack 6 cm into the floor on frames 100-104 moves FP's worst frame there."""
    shot = copy_shot(paper_shot, tmp_path / "sunk")
    stage = Usd.Stage.Open(str(shot))
    translations = stage.GetPrimAtPath("/Shot/Cast/Jack/Anim").GetAttribute("translations")
    user = Sdf.Layer.CreateNew(str(tmp_path / "sunk" / "sink.usda"))
    user.timeCodesPerSecond = stage.GetTimeCodesPerSecond()  # USD's default 24 would rescale the samples
    spec = Sdf.CreatePrimInLayer(user, "/Shot/Cast/Jack/Anim")
    spec.specifier = Sdf.SpecifierOver
    attribute = Sdf.AttributeSpec(spec, "translations", Sdf.ValueTypeNames.Float3Array)
    for time in translations.GetTimeSamples():
        values = np.array(translations.Get(time))
        if 100 <= time <= 104:
            values[0, 2] -= 0.06
        user.SetTimeSample(attribute.path, time, values)
    user.Save()
    root = Sdf.Layer.FindOrOpen(str(shot))
    root.subLayerPaths.insert(0, "./sink.usda")
    root.Save()
    worst = ShotState(shot).timeline([])["worst"]["Jack"]["FP"]
    assert 100 <= worst["frame"] <= 104 and worst["value"] > 0.03


def test_muting_lists_hand_poses_and_what_a_shadowed_layer_did(paper_shot, serve):
    base = serve(paper_shot)
    status, hands = get_json(base + "/api/changes?muted=hands.usda")
    assert status == 200
    kinds = {(row["kind"], row["character"]) for row in hands["changes"]}
    assert {("hands", "Amy"), ("hands", "Jack")} <= kinds
    assert not any(row["kind"] in ("motion", "camera", "orders") for row in hands["changes"])
    # motion.usda alone changes nothing composed (sync/collision/hands re-author the animation),
    # but its own contribution (every stronger layer muted) is the whole animation and the timings.
    status, motion = get_json(base + "/api/changes?muted=motion.usda")
    assert not [row for row in motion["changes"] if row["kind"] == "motion"]
    own = motion["own"]["motion.usda"]
    assert {row["character"] for row in own if row["kind"] == "motion"} == {"Amy", "Jack"}
    assert any(row["kind"] == "orders" and "not played" in row["text"] for row in own)
    status, camera = get_json(base + "/api/changes?muted=camera.usda")
    assert [row["kind"] for row in camera["changes"]] == ["camera"]
    status, lights = get_json(base + "/api/changes?muted=lights.usda")
    assert lights["changes"] == [] and lights["own"] == {"lights.usda": []}


def test_muting_a_module_mutes_the_sublayers_it_recorded(paper_shot):
    """motion.usda's timelines are stacked in the shot's root layer beside it: muting it mutes them."""
    state = ShotState(paper_shot)
    stage = state.stage(["sync.usda", "collision.usda", "feet.usda", "hands.usda", "motion.usda"])
    animation = stage.GetPrimAtPath("/Shot/Cast/Amy/Anim").GetAttribute("rotations")
    folders = {spec.layer.identifier.rsplit("/", 2)[-2] for spec in animation.GetPropertyStack()}
    assert folders and not folders & {"motion", "sync", "collision", "feet", "hands"}


def test_render_this_frame_at_the_preview_preset_writes_nothing_into_the_shot(paper_shot, serve):
    import io
    import time
    import urllib.request

    from PIL import Image

    base = serve(paper_shot)
    frame = int(Usd.Stage.Open(str(paper_shot)).GetEndTimeCode()) // 2  # a frame inside the shot, however long the build made it
    folder = paper_shot.parent
    before = sorted((p, p.stat().st_mtime_ns) for p in folder.rglob("*") if p.is_file())
    started = time.perf_counter()
    with urllib.request.urlopen(base + f"/api/render?frame={frame}&muted=hands.usda", timeout=600) as response:
        assert response.headers["Content-Type"] == "image/png"
        image = np.asarray(Image.open(io.BytesIO(response.read())).convert("RGB"))
    first = time.perf_counter() - started
    assert image.shape == (180, 320, 3) and image.std() > 10
    started = time.perf_counter()
    with urllib.request.urlopen(base + f"/api/render?frame={frame}&muted=hands.usda", timeout=60) as response:
        assert np.array_equal(np.asarray(Image.open(io.BytesIO(response.read())).convert("RGB")), image)
    assert time.perf_counter() - started < first  # the same layer state and frame: the cached still
    assert sorted((p, p.stat().st_mtime_ns) for p in folder.rglob("*") if p.is_file()) == before
    for query, words in (("frame=99999", "outside the shot's frames"), ("", "needs ?frame=N")):
        status, document = get_json(base + "/api/render?" + query)
        assert status == 409 and words in document["error"]
