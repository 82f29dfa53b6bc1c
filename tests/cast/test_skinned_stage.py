"""The render path's fast posing: one sparse product per skeleton equals UsdSkel mesh by mesh."""
import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdSkel, Vt

from pipeline.body.normals import TopologyNormals, vertex_normals
from pipeline.usdio.deform import SkinnedStage


def _posed_stage(cast_layer):
    """The default cast over an animation: every joint turned by a few degrees per frame, the root walking."""
    stage = Usd.Stage.CreateInMemory()
    stage.GetRootLayer().subLayerPaths.append(cast_layer.identifier)
    rng = np.random.default_rng(3)
    for name in ("Jack", "Amy"):
        animation = UsdSkel.Animation(stage.GetPrimAtPath(f"/Shot/Cast/{name}/Anim"))
        rest_rotations = np.array(animation.GetRotationsAttr().Get())
        rest_translations = np.array(animation.GetTranslationsAttr().Get())
        for frame in range(4):
            turn = rng.normal(0.0, 0.15, (len(rest_rotations), 3))
            rotations = [Gf.Quatf(*q) * Gf.Quatf(float(np.cos(np.linalg.norm(t) / 2)),
                                                 *(np.sin(np.linalg.norm(t) / 2) * t / np.linalg.norm(t)).tolist())
                         for q, t in zip(rest_rotations[:, [3, 0, 1, 2]].tolist(), turn)]
            translations = rest_translations.copy()
            translations[0] += (0.3 * frame, 0.1 * frame, 0.0)
            animation.GetRotationsAttr().Set(Vt.QuatfArray(rotations), frame)
            animation.GetTranslationsAttr().Set(Vt.Vec3fArray.FromNumpy(translations.astype(np.float32)), frame)
    # A character moved in the set: its SkelRoot carries a transform.
    UsdGeom.Xformable(stage.GetPrimAtPath("/Shot/Cast/Amy")).AddTranslateOp().Set((1.0, -2.0, 0.0))
    return stage


def test_skinned_stage_matches_usdskel(cast_layer):
    stage = _posed_stage(cast_layer)
    deform = SkinnedStage(stage)
    cache = UsdSkel.Cache()
    checked = 0
    for name in ("Jack", "Amy"):
        root = UsdSkel.Root(stage.GetPrimAtPath(f"/Shot/Cast/{name}"))
        cache.Populate(root, Usd.PrimDefaultPredicate)
        binding = cache.ComputeSkelBindings(root, Usd.PrimDefaultPredicate)[0]
        skeleton_query = cache.GetSkelQuery(binding.GetSkeleton())
        for query in binding.GetSkinningTargets():
            path = str(query.GetPrim().GetPath())
            for frame in (0.0, 2.0, 3.0):
                time = Usd.TimeCode(frame)
                points = UsdGeom.PointBased(query.GetPrim()).GetPointsAttr().Get(time)
                query.ComputeSkinnedPoints(skeleton_query.ComputeSkinningTransforms(time), points, time)
                world = np.asarray(UsdGeom.Xformable(skeleton_query.GetSkeleton().GetPrim())
                                   .ComputeLocalToWorldTransform(time))
                expected = np.asarray(points, dtype=np.float64) @ world[:3, :3] + world[3, :3]
                np.testing.assert_allclose(deform(path, frame), expected, atol=1e-6)
                checked += 1
    assert checked >= 2 * 3 * 9
    assert deform("/Shot/Scene/Sofa", 0.0) is None, "meshes no skeleton binds are left to the caller"
    assert np.ptp(deform("/Shot/Cast/Amy/Body", 3.0)[:, 0]) > 0.3, "the pose moved the body"


def test_dual_quaternion_meshes_are_left_to_usdskel(cast_layer):
    stage = _posed_stage(cast_layer)
    UsdSkel.BindingAPI(stage.GetPrimAtPath("/Shot/Cast/Jack/Top")).GetPrim().CreateAttribute(
        "primvars:skel:skinningMethod", Sdf.ValueTypeNames.Token, False).Set(UsdSkel.Tokens.dualQuaternion)
    deform = SkinnedStage(stage)
    assert deform("/Shot/Cast/Jack/Top", 1.0) is None and deform("/Shot/Cast/Jack/Body", 1.0) is not None


def test_topology_normals_equal_vertex_normals(cast_layer):
    stage = Usd.Stage.Open(cast_layer)
    mesh = UsdGeom.Mesh(stage.GetPrimAtPath("/Shot/Cast/Jack/Body"))
    points = np.asarray(mesh.GetPointsAttr().Get(), dtype=np.float32)
    triangles = np.asarray(mesh.GetFaceVertexIndicesAttr().Get()).reshape(-1, 3)
    normals = TopologyNormals(triangles, len(points))
    bent = points + np.random.default_rng(1).normal(0.0, 0.005, points.shape).astype(np.float32)
    for pose in (points, bent):
        # Reference: every triangle's area-weighted normal (float32 cross products, as the points)
        # added to its corners one by one.
        a, b, c = (pose[triangles[:, i]] for i in range(3))
        summed = np.zeros((len(pose), 3))
        np.add.at(summed, triangles.ravel(), np.repeat(np.cross(b - a, c - a), 3, axis=0).astype(np.float64))
        expected = summed / np.linalg.norm(summed, axis=1, keepdims=True)
        np.testing.assert_allclose(normals(pose), expected, atol=1e-6)
        np.testing.assert_array_equal(normals(pose), vertex_normals(pose, triangles))
    assert np.allclose(np.linalg.norm(normals(bent), axis=1), 1.0, atol=1e-5)
    flipped = TopologyNormals(triangles[:, ::-1], len(points))(points)
    assert np.allclose(flipped, -normals(points), atol=1e-6), "winding decides the side"
