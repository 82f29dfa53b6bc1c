"""export-anim: a character's animation retargeted onto a Y-up, centimetre rig by names."""
import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel

from pipeline.cast.export import Z_UP_TO_Y_UP


def _world_positions(skeleton: UsdSkel.Skeleton, time: float) -> np.ndarray:
    query = UsdSkel.Cache().GetSkelQuery(skeleton)
    return np.array([m.ExtractTranslation() for m in query.ComputeJointSkelTransforms(time)])


def _rig_from(stage: Usd.Stage, path) -> None:
    """A rig like an artist's: Y-up, centimetres, joint names without the mixamo prefix,
    in the same rest pose as Jack's (so joint positions must match after export)."""
    source = UsdSkel.Skeleton(stage.GetPrimAtPath("/Shot/Cast/Jack/Skel"))
    joints = ["/".join(part.replace("mixamorig_", "") for part in str(j).split("/"))
              for j in source.GetJointsAttr().Get()]
    rest = []
    for index, matrix in enumerate(source.GetRestTransformsAttr().Get()):
        column = np.array(matrix).T  # USD matrices are row-vector
        if index == 0:
            column[:3, :] = Z_UP_TO_Y_UP @ column[:3, :]
        column[:3, 3] *= 100.0
        rest.append(column)
    world = {}
    for joint, column in zip(joints, rest):
        parent = joint.rsplit("/", 1)[0] if "/" in joint else None
        world[joint] = world[parent] @ column if parent else column
    rig = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(rig, UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(rig, 0.01)
    UsdSkel.Root.Define(rig, "/Rig")
    skeleton = UsdSkel.Skeleton.Define(rig, "/Rig/Skeleton")
    skeleton.CreateJointsAttr(joints)
    skeleton.CreateRestTransformsAttr([Gf.Matrix4d(m.T.tolist()) for m in rest])
    skeleton.CreateBindTransformsAttr([Gf.Matrix4d(world[j].T.tolist()) for j in joints])
    rig.GetRootLayer().Save()


def test_export_anim_reproduces_the_motion_on_another_rig(paper_shot, tmp_path, cli):
    stage = Usd.Stage.Open(str(paper_shot))
    _rig_from(stage, tmp_path / "rig.usda")
    code, _, err = cli("export-anim", paper_shot, "--character", "Jack", "--to", tmp_path / "rig.usda")
    assert code == 0, err
    out = Usd.Stage.Open(str(tmp_path / "rig.Jack.anim.usda"))
    target = UsdSkel.Skeleton(out.GetPrimAtPath("/Rig/Skeleton"))
    assert UsdSkel.BindingAPI(target).GetAnimationSourceRel().GetTargets() == [Sdf.Path("/Rig/Skeleton_JackAnim")]
    source = UsdSkel.Skeleton(stage.GetPrimAtPath("/Shot/Cast/Jack/Skel"))
    for time in (0, 40, 150):
        ours = _world_positions(source, time)
        theirs = _world_positions(target, time) / 100.0 @ Z_UP_TO_Y_UP  # back to metres, Z-up
        error = np.abs(ours - theirs).max()
        assert error < 1e-3, f"frame {time}: joints differ by {error:.4f} m"


def test_export_anim_names_the_missing_character(paper_shot, tmp_path, cli):
    stage = Usd.Stage.Open(str(paper_shot))
    _rig_from(stage, tmp_path / "rig.usda")
    code, _, err = cli("export-anim", paper_shot, "--character", "Bob", "--to", tmp_path / "rig.usda")
    assert code == 2 and "Bob" in err and "Jack" in err
