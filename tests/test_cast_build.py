"""The cast module through the graph: skinned characters from the orders."""
import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdSkel

from tests.conftest import composed_without, copy_shot, subtree


def test_every_character_is_a_bound_skeleton(paper_shot):
    stage = Usd.Stage.Open(str(paper_shot))
    cache = UsdSkel.Cache()
    for name in ("Jack", "Amy"):
        root = UsdSkel.Root(stage.GetPrimAtPath(f"/Shot/Cast/{name}"))
        assert root and root.GetPrim().HasAPI("CrafterCharacterAPI")
        cache.Populate(root, Usd.PrimDefaultPredicate)
        bindings = cache.ComputeSkelBindings(root, Usd.PrimDefaultPredicate)
        assert len(bindings) == 1
        targets = {str(t.GetPrim().GetName()) for t in bindings[0].GetSkinningTargets()}
        assert {"Body", "Markers", "Proxy"} <= targets
        skeleton = UsdSkel.Skeleton(stage.GetPrimAtPath(f"/Shot/Cast/{name}/Skel"))
        assert len(skeleton.GetJointsAttr().Get()) == 52
        assert not UsdGeom.Xformable(skeleton).GetOrderedXformOps(), "the Skeleton stays untransformed"
        markers = UsdGeom.Points(stage.GetPrimAtPath(f"/Shot/Cast/{name}/Markers"))
        assert len(markers.GetPointsAttr().Get()) == 67
        assert markers.GetPurposeAttr().Get() == UsdGeom.Tokens.guide


def test_characters_differ(paper_shot):
    stage = Usd.Stage.Open(str(paper_shot))
    heights = [np.ptp(np.asarray(UsdGeom.Mesh(stage.GetPrimAtPath(f"/Shot/Cast/{n}/Body")).GetPointsAttr().Get())[:, 2])
               for n in ("Jack", "Amy")]
    assert all(1.4 < h < 2.1 for h in heights) and abs(heights[0] - heights[1]) > 0.02


def test_user_body_parameters_win(built_shots, tmp_path, cli):
    shot = copy_shot(built_shots("bedroom"), tmp_path)
    layer = Sdf.Layer.FindOrOpen(str(shot))
    spec = Sdf.CreatePrimInLayer(layer, "/Shot/Cast/Jack")
    Sdf.AttributeSpec(spec, "crafter:height", Sdf.ValueTypeNames.Float).default = 0.9
    layer.Save()
    code, _, err = cli("build", shot)
    assert code == 0, err
    stage = Usd.Stage.Open(str(shot))
    points = np.asarray(UsdGeom.Mesh(stage.GetPrimAtPath("/Shot/Cast/Jack/Body")).GetPointsAttr().Get())
    assert np.ptp(points[:, 2]) > 2.0
    Sdf.AttributeSpec(Sdf.CreatePrimInLayer(layer, "/Shot/Cast/Bob"), "crafter:height",
                      Sdf.ValueTypeNames.Float).default = 0.5
    layer.Save()
    code, _, err = cli("build", shot)
    assert code == 2 and "Bob" in err


def test_muting_the_cast_removes_the_characters(paper_shot):
    stage = composed_without(paper_shot, paper_shot.with_name("shot.layers") / "cast.usda")
    # The motion layers above still hold overs on the characters' Anim prims.
    assert not stage.GetPrimAtPath("/Shot/Cast/Jack").IsDefined()
    assert not stage.GetPrimAtPath("/Shot/Cast/Jack/Skel")


def test_cast_layer_matches_golden(paper_shot, golden):
    layer = Sdf.Layer.OpenAsAnonymous(str(paper_shot.with_name("shot.layers") / "cast.usda"))
    golden(subtree(layer, "/Shot/Cast"), "cast_living_room", root=str(paper_shot.parent))


def test_cast_passes_check(paper_shot, cli):
    code, out, _ = cli("check", paper_shot, "--json")
    assert code == 0, out
