"""Translation unit tests: topology, primvars, materials, camera, dome orientation, skinning."""
from __future__ import annotations

import math

import numpy as np
from pxr import Gf, Usd, UsdLux, UsdShade, UsdSkel, Vt

from pipeline.render.sensor import WIDE_MASTER, camera_at
from pipeline.render.translate import StageScene, fan_triangulate
from tests.render.stages import (bind, box, camera, new_stage, preview_material, quad,
                                 write_latlong, write_split_texture)


def test_fan_triangulation_of_mixed_polygons():
    triangles, faces = fan_triangulate(np.array([3, 4, 5, 2]))
    assert triangles.tolist() == [[0, 1, 2], [3, 4, 5], [3, 5, 6],
                                  [7, 8, 9], [7, 9, 10], [7, 10, 11]]
    assert faces.tolist() == [0, 1, 1, 2, 2, 2]


def _shapes(scene: StageScene) -> dict:
    return {shape.id(): shape for shape in scene.scene.shapes()}


def test_face_varying_uvs_split_vertices_and_flip_v(tmp_path):
    stage = new_stage(tmp_path / "uv.usda")
    quad(stage, "/Shot/Scene/Q", [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]],
         st=[[0, 0], [1, 0], [1, 1], [0, 1]])
    camera(stage, "/Shot/Cameras/C", eye=[0.5, -3, 0.5], target=[0.5, 0, 0.5])
    scene = StageScene(stage, 0, (8, 8))
    params = scene.shape_parameters("mesh_00000")
    assert len(np.array(params["faces"])) == 6
    uv = np.array(params["vertex_texcoords"]).reshape(-1, 2)
    positions = np.array(params["vertex_positions"]).reshape(-1, 3)
    top = positions[:, 2] > 0.5
    np.testing.assert_allclose(uv[top, 1], 0.0)  # st t = 1 (image top) -> Mitsuba v = 0
    np.testing.assert_allclose(uv[~top, 1], 1.0)


def test_textured_quad_is_right_side_up(tmp_path):
    write_split_texture(tmp_path / "split.png")  # top red, bottom green
    stage = new_stage(tmp_path / "tex.usda")
    card = quad(stage, "/Shot/Scene/Card", [[-1, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]],
                st=[[0, 0], [1, 0], [1, 1], [0, 1]])
    bind(card, preview_material(stage, "/Shot/Looks/Card", (1, 1, 1), roughness=1.0,
                                texture="./split.png"))
    UsdLux.DomeLight.Define(stage, "/Shot/Lights/Dome").CreateIntensityAttr(1.0)
    camera(stage, "/Shot/Cameras/C", eye=[0, -2.5, 0], target=[0, 0, 0], focal_mm=40)
    stage.GetRootLayer().Save()
    image = StageScene(stage, 0, (16, 16)).render(16)
    top, bottom = image[2:6, 4:12].mean(axis=(0, 1)), image[10:14, 4:12].mean(axis=(0, 1))
    assert top[0] > 3 * top[1] and bottom[1] > 3 * bottom[0]
    np.testing.assert_allclose(top[0], (230 / 255) ** 2.2, rtol=0.15)  # sRGB decoded, lit by 1


def test_camera_fov_and_orientation(tmp_path):
    stage = new_stage(tmp_path / "cam.usda")
    camera(stage, "/Shot/Cameras/C", eye=[1, 2, 3], target=[1, 5, 3], focal_mm=18, aperture_mm=36)
    view = camera_at(stage, Usd.TimeCode(0))
    assert view.name == "/Shot/Cameras/C"
    assert math.isclose(view.fov_x_deg, 90.0, abs_tol=1e-4)  # 2 atan(36 / (2 * 18))
    forward = view.mitsuba_to_world()[:3, 2]  # Mitsuba looks along local +Z
    np.testing.assert_allclose(forward, [0, 1, 0], atol=1e-6)
    np.testing.assert_allclose(view.mitsuba_to_world()[:3, 3], [1, 2, 3])


def test_wide_master_frames_a_scene_without_cameras(tmp_path):
    stage = new_stage(tmp_path / "room.usda")
    quad(stage, "/Shot/Scene/Floor", [[0, 0, 0], [5, 0, 0], [5, 4, 0], [0, 4, 0]])
    box(stage, "/Shot/Scene/Ceiling", [0, 0, 2.6], [5, 4, 2.7])
    view = camera_at(stage, Usd.TimeCode(0))
    assert view.name == WIDE_MASTER
    eye = view.to_world[:3, 3]
    assert 0 < eye[0] < 5 and 0 < eye[1] < 4 and math.isclose(eye[2], 1.6)
    forward = -view.to_world[:3, 2]
    to_centre = np.array([2.5, 2.0, 1.0]) - eye
    assert forward @ to_centre / np.linalg.norm(to_centre) > 0.99


def _floor_brightness(tmp_path, rows: slice, name: str) -> float:
    write_latlong(tmp_path / f"{name}.exr", bright_rows=rows, bright=20.0, base=0.0)
    stage = new_stage(tmp_path / f"{name}.usda")
    floor = quad(stage, "/Shot/Scene/Floor", [[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]],
                 double_sided=False)
    bind(floor, preview_material(stage, "/Shot/Looks/Floor", (0.5, 0.5, 0.5), roughness=1.0))
    dome = UsdLux.DomeLight.Define(stage, "/Shot/Lights/Dome")
    dome.CreateTextureFileAttr(f"./{name}.exr")
    camera(stage, "/Shot/Cameras/C", eye=[0, -1, 3], target=[0, 0, 0])
    stage.GetRootLayer().Save()
    return float(StageScene(stage, 0, (16, 16)).render(16)[..., :3].mean())


def test_dome_top_of_latlong_is_up_in_z_up_stage(tmp_path):
    from_above = _floor_brightness(tmp_path, slice(0, 4), "up")
    from_below = _floor_brightness(tmp_path, slice(28, 32), "down")
    assert from_above > 1.0 and from_above > 50 * max(from_below, 1e-3)


def test_geom_subsets_split_mesh_by_material(tmp_path):
    stage = new_stage(tmp_path / "subsets.usda")
    mesh = box(stage, "/Shot/Scene/Box", [0, 0, 0], [1, 1, 1])
    red = preview_material(stage, "/Shot/Looks/Red", (1, 0, 0), roughness=1.0)
    grey = preview_material(stage, "/Shot/Looks/Grey", (0.5, 0.5, 0.5), roughness=1.0)
    bind(mesh, grey)
    subset = UsdShade.MaterialBindingAPI(mesh.GetPrim()).CreateMaterialBindSubset(
        "Top", Vt.IntArray([1]))
    UsdShade.MaterialBindingAPI.Apply(subset.GetPrim()).Bind(red)
    camera(stage, "/Shot/Cameras/C", eye=[3, -3, 3], target=[0.5, 0.5, 0.5])
    scene = StageScene(stage, 0, (8, 8))
    params = {key: scene.shape_parameters(key) for key in ("mesh_00000", "mesh_00001")}
    faces = {key: len(np.array(params[key]["faces"])) // 3 for key in params}
    assert faces == {"mesh_00000": 2, "mesh_00001": 10}
    colours = {key: np.array(params[key]["bsdf.reflectance.value"]).ravel() for key in params}
    np.testing.assert_allclose(colours["mesh_00000"], [1, 0, 0])
    np.testing.assert_allclose(colours["mesh_00001"], [0.5, 0.5, 0.5])


def test_skinned_and_animated_meshes_update_in_place(tmp_path):
    stage = new_stage(tmp_path / "skel.usda")
    root = UsdSkel.Root.Define(stage, "/Shot/Cast/Bar")
    skeleton = UsdSkel.Skeleton.Define(stage, "/Shot/Cast/Bar/Skel")
    skeleton.CreateJointsAttr(["root"])
    rest = Gf.Matrix4d(1)
    skeleton.CreateBindTransformsAttr(Vt.Matrix4dArray([rest]))
    skeleton.CreateRestTransformsAttr(Vt.Matrix4dArray([rest]))
    animation = UsdSkel.Animation.Define(stage, "/Shot/Cast/Bar/Anim")
    animation.CreateJointsAttr(["root"])
    animation.CreateTranslationsAttr().Set(Vt.Vec3fArray([Gf.Vec3f(0, 0, 0)]), 0)
    animation.CreateTranslationsAttr().Set(Vt.Vec3fArray([Gf.Vec3f(2, 0, 0)]), 1)
    animation.CreateRotationsAttr().Set(Vt.QuatfArray([Gf.Quatf(1)]))
    animation.CreateScalesAttr().Set(Vt.Vec3hArray([Gf.Vec3h(1, 1, 1)]))
    UsdSkel.BindingAPI.Apply(skeleton.GetPrim()).CreateAnimationSourceRel().SetTargets(
        [animation.GetPath()])
    body = box(stage, "/Shot/Cast/Bar/Body", [0, 0, 0], [0.2, 0.2, 1])
    binding = UsdSkel.BindingAPI.Apply(body.GetPrim())
    binding.CreateSkeletonRel().SetTargets([skeleton.GetPath()])
    binding.CreateJointIndicesPrimvar(True, 1).Set(Vt.IntArray([0]))
    binding.CreateJointWeightsPrimvar(True, 1).Set(Vt.FloatArray([1.0]))
    binding.CreateGeomBindTransformAttr(Gf.Matrix4d(1))
    box(stage, "/Shot/Scene/Floor", [-2, -2, -0.1], [4, 2, 0])
    camera(stage, "/Shot/Cameras/C", eye=[1, -6, 1], target=[1, 0, 0.5])
    scene = StageScene(stage, 0, (8, 8))
    assert [d.path for d in scene.deforming] == ["/Shot/Cast/Bar/Body"]
    key = scene.deforming[0].pieces[0].key
    # The static floor sits in the instanced shape group, outside the per-frame rebuild.
    static_key = next(k for k in scene.shapes if k != key)
    assert f"{static_key}.vertex_positions" not in scene.params.keys()
    assert len(np.array(scene.shape_parameters(static_key)["faces"])) == 36
    before = np.array(scene.params[f"{key}.vertex_positions"]).reshape(-1, 3)
    scene.set_time(1)
    after = np.array(scene.params[f"{key}.vertex_positions"]).reshape(-1, 3)
    np.testing.assert_allclose(after - before, np.tile([2, 0, 0], (len(before), 1)), atol=1e-5)
    # A deform callback replaces the evaluation (world points, metres).
    moved = StageScene(stage, 0, (8, 8), deform=lambda path, time: before + [0, 0, time])
    moved.set_time(3)
    np.testing.assert_allclose(
        np.array(moved.params[f"{key}.vertex_positions"]).reshape(-1, 3), before + [0, 0, 3])


def test_wide_master_does_not_stand_in_a_corner_lamp(tmp_path):
    # A floor lamp (or a wardrobe) in every corner: the lens steps in from each corner until it is clear
    # of them, instead of rendering the inside of one.
    stage = new_stage(tmp_path / "lamps.usda")
    quad(stage, "/Shot/Scene/Floor", [[0, 0, 0], [5, 0, 0], [5, 4, 0], [0, 4, 0]])
    box(stage, "/Shot/Scene/Ceiling", [0, 0, 2.6], [5, 4, 2.7])
    lamps = [([0.1, 0.1], [0.6, 0.6]), ([4.4, 0.1], [4.9, 0.6]), ([0.1, 3.4], [0.6, 3.9]), ([4.4, 3.4], [4.9, 3.9])]
    for k, (low, high) in enumerate(lamps):
        box(stage, f"/Shot/Scene/Lamp_{k}", [*low, 0], [*high, 1.8])
    eye = camera_at(stage, Usd.TimeCode(0)).to_world[:3, 3]
    assert 0 < eye[0] < 5 and 0 < eye[1] < 4
    for low, high in lamps:
        gap = np.maximum(np.maximum(np.array(low) - eye[:2], eye[:2] - np.array(high)), 0.0)
        assert np.linalg.norm(gap) >= 0.15


def test_wide_master_stays_in_the_room_when_a_door_swings_out_through_its_wall(tmp_path):
    # The bedroom preset's door leaf, open, reaches 0.8 m beyond the south wall: the corners of
    # everything put the lens outside the room, looking at the back of a wall.
    stage = new_stage(tmp_path / "door.usda")
    quad(stage, "/Shot/Scene/Floor", [[-2.6, -2.1, 0], [2.6, -2.1, 0], [2.6, 2.1, 0], [-2.6, 2.1, 0]])
    box(stage, "/Shot/Scene/Wall_South", [-2.6, -2.1, 0], [2.6, -2.0, 2.6])
    box(stage, "/Shot/Scene/Wall_North", [-2.6, 2.0, 0], [2.6, 2.1, 2.6])
    box(stage, "/Shot/Scene/Wall_West", [-2.6, -2.0, 0], [-2.5, 2.0, 2.6])
    box(stage, "/Shot/Scene/Wall_East", [2.5, -2.0, 0], [2.6, 2.0, 2.6])
    box(stage, "/Shot/Scene/Door", [-1.95, -2.93, 0], [-1.05, -1.99, 2.1])
    # The furniture stands in the north half: the south corners see the most of it.
    box(stage, "/Shot/Scene/Bed", [-0.4, -0.13, 0], [1.0, 1.95, 0.95])
    box(stage, "/Shot/Scene/Nightstand_01", [-0.92, 1.47, 0], [-0.43, 1.95, 0.45])
    box(stage, "/Shot/Scene/Nightstand_02", [1.03, 1.47, 0], [1.52, 1.95, 0.45])
    box(stage, "/Shot/Scene/Wardrobe", [-2.45, -1.0, 0], [-1.79, 1.0, 2.36])
    eye = camera_at(stage, Usd.TimeCode(0)).to_world[:3, 3]
    assert -2.5 < eye[0] < 2.5 and -2.0 < eye[1] < 2.0
