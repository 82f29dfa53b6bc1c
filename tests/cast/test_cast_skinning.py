"""Acceptance: numpy LBS, UsdSkel's ComputeSkinnedPoints and anny's forward pass agree to 1e-4 m."""

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdSkel

from pipeline.body.kinematics import forward_kinematics, local_from_world
from pipeline.body.skinning import skin
from pipeline.cast.build import cast_characters, DEFAULT_CAST
from pipeline.usdio.skel import read_animation, write_animation

from anny_reference import anny_posed

FRAMES = 24
TOLERANCE_M = 1e-4


def usd_skinned(stage, prim_path, times):
    cache = UsdSkel.Cache()
    root = UsdSkel.Root(stage.GetPrimAtPath(prim_path))
    cache.Populate(root, Usd.PrimDefaultPredicate)
    out = {}
    for binding in cache.ComputeSkelBindings(root, Usd.PrimDefaultPredicate):
        query = cache.GetSkelQuery(binding.GetSkeleton())
        for target in binding.GetSkinningTargets():
            points_attr = UsdGeom.PointBased(target.GetPrim()).GetPointsAttr()
            frames = []
            for time in times:
                points = points_attr.Get(time)
                assert target.ComputeSkinnedPoints(query.ComputeSkinningTransforms(time), points, time)
                frames.append(np.array(points))
            out[target.GetPrim().GetName()] = np.stack(frames)
    return out


def test_numpy_usdskel_and_anny_agree(cast_layer):
    characters = cast_characters(DEFAULT_CAST, 0)
    # As in a shot: the animation layer is stronger than the cast layer.
    animation_layer = Sdf.Layer.CreateAnonymous(".usdc")
    shot = Sdf.Layer.CreateAnonymous(".usda")
    shot.subLayerPaths = [animation_layer.identifier, cast_layer.identifier]
    stage = Usd.Stage.Open(shot)
    times = np.arange(FRAMES, dtype=float)
    for index, character in enumerate(characters):
        body = character.body
        anny_vertices, anny_world = anny_posed(body, FRAMES, seed=index)
        rotations, root = local_from_world(body, anny_world)
        world = forward_kinematics(body, rotations, root)
        np.testing.assert_allclose(world, anny_world, atol=1e-6)
        ours = skin(body, world)
        assert np.abs(ours - anny_vertices).max() < TOLERANCE_M
        assert np.abs(skin(body, world, "markers") - anny_vertices[:, body.marker_vertices]).max() < TOLERANCE_M

        path = f"/Shot/Cast/{character.name}"
        write_animation(animation_layer, f"{path}/Anim", body.joint_paths, rotations, root, times, body.rest_local_translations)
        read_rotations, read_root, read_times = read_animation(stage, character.name)
        np.testing.assert_array_equal(read_times, times)
        np.testing.assert_allclose(np.abs(np.sum(read_rotations * rotations, -1)), 1.0, atol=1e-6)
        np.testing.assert_allclose(read_root, root, atol=1e-5)

        usd = usd_skinned(stage, path, times)
        assert np.abs(usd["Body"] - ours).max() < TOLERANCE_M
        assert np.abs(usd["Body"] - anny_vertices).max() < TOLERANCE_M
        assert np.abs(usd["Markers"] - anny_vertices[:, body.marker_vertices]).max() < TOLERANCE_M
        assert np.abs(usd["Proxy"] - skin(body, world, "proxy")).max() < TOLERANCE_M
