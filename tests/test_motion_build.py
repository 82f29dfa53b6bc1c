"""The motion module through the graph: timelines, clips, order frame ranges."""
import json

import numpy as np
from pxr import Usd, UsdSkel

from tests.conftest import composed_without, copy_shot


def test_orders_get_frame_ranges_and_the_timeline_plays(paper_shot, cli):
    document = json.loads(cli("orders", paper_shot, "--json")[1])
    stage = Usd.Stage.Open(str(paper_shot))
    assert stage.GetEndTimeCode() > 60
    for name, rows in document["characters"].items():
        starts = [row["startFrame"] for row in rows]
        assert starts[0] == 0 and starts == sorted(starts)
        assert all(row["endFrame"] >= row["startFrame"] for row in rows)
        anim = UsdSkel.Animation(stage.GetPrimAtPath(f"/Shot/Cast/{name}/Anim"))
        roots = np.array([anim.GetTranslationsAttr().Get(t)[0] for t in range(0, rows[-1]["endFrame"], 15)])
        assert np.linalg.norm(np.diff(roots[:, :2], axis=0), axis=1).sum() > 1.0, f"{name} does not move"


def test_each_clip_layer_alone_is_a_skel_animation(paper_shot):
    for clip in (paper_shot.with_name("shot.layers") / "motion").rglob("*.usdc"):
        stage = Usd.Stage.Open(str(clip))
        anim = UsdSkel.Animation(stage.GetDefaultPrim())
        assert anim and len(anim.GetJointsAttr().Get()) == 52
        assert anim.GetRotationsAttr().GetNumTimeSamples() > 0


def test_muting_a_timeline_leaves_the_rest_pose(paper_shot):
    layers = paper_shot.with_name("shot.layers")
    # The override layers above re-author whole arrays, so they are muted too.
    overrides = [layers / f"{name}.usda" for name in ("sync", "collision", "feet", "hands")]
    stage = composed_without(paper_shot, layers / "motion" / "Jack.usda", *overrides)
    anim = UsdSkel.Animation(stage.GetPrimAtPath("/Shot/Cast/Jack/Anim"))
    assert anim.GetRotationsAttr().GetNumTimeSamples() == 0
    amy = UsdSkel.Animation(stage.GetPrimAtPath("/Shot/Cast/Amy/Anim"))
    assert amy.GetRotationsAttr().GetNumTimeSamples() > 0 or Usd.ClipsAPI(amy.GetPrim()).GetClipAssetPaths()


def test_everyone_idles_to_the_shot_end(paper_shot):
    stage = Usd.Stage.Open(str(paper_shot))
    lengths = set()
    for name in ("Jack", "Amy"):
        anim = UsdSkel.Animation(stage.GetPrimAtPath(f"/Shot/Cast/{name}/Anim"))
        lengths.add(len(anim.GetTranslationsAttr().GetTimeSamples()))
    assert len(lengths) == 1 and lengths.pop() == stage.GetEndTimeCode() + 1


def test_an_interaction_without_an_action_idles_and_is_reported(built_shots, tmp_path, cli):
    # A bracket file's interaction text describes no library action: idle in place, one line, `check`
    # reports it (a text that does describe one is named at orders time: tests/plot/test_validate.py).
    orders = tmp_path / "orders.txt"
    orders.write_text("Jack: [window | None | HHI: one person juggles balls for the other.]\n"
                      "Amy: [door | None | HHI: one person juggles balls for the other.]\n")
    shot = copy_shot(built_shots("living_room"), tmp_path / "shot")
    assert cli("new", shot, "--force", "--orders-file", orders, "--cast", "Jack:male,Amy:female")[0] == 0
    code, _, err = cli("build", shot, "--force")
    assert code == 0, err
    lines = [line for line in err.splitlines() if "does not have" in line]
    assert len(lines) == 1 and "juggles balls" in lines[0] and "idle" in lines[0], err
    report = json.loads(cli("check", shot, "--json")[1])
    assert [record["played"] for record in report["unplayed"]] == ["idle"]
    assert any(line.startswith("unplayed:") for line in report["warnings"])
    code, _, err = cli("build", shot, "--closest")
    assert code == 0, err
    report = json.loads(cli("check", shot, "--json")[1])
    played = [record["played"] for record in report["unplayed"]]
    assert len(played) == 1 and played[0] != "idle" and played[0] in lines[0], (played, lines[0])
