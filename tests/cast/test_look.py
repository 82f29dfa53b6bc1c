"""The default look: hair, eyes, brows and garments generated from the body, skinned with it."""

import numpy as np
import pytest
from scipy.spatial import cKDTree
from pxr import Gf, Sdf, UsdGeom, UsdShade, UsdSkel

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply
from pipeline.body.skinning import skin, skin_points
from pipeline.cast.build import DEFAULT_CAST, cast_characters
from pipeline.cast.character import Character
from pipeline.cast.garments import HAIR_STYLES
from pipeline.cast.module import user_look_parameters
from pipeline.errors import CastError
from pipeline.shot import Shot
from pipeline.usdio.skel import read_body

GARMENTS = ("Hair", "Brows", "Eyes", "Top", "Bottom", "Shoes")


def _posed(body, frames=3):
    rotations = np.broadcast_to(body.rest_local_rotations, (frames, body.joint_count, 4)).copy()
    bend = axis_angle_to_quat(np.array([[0.9, 0.0, 0.0], [0.0, 0.0, 0.5], [0.3, 0.2, 0.0]]))
    for joint in ("LeftUpLeg", "Spine1", "Head"):
        index = body.joint_index(joint)
        rotations[:, index] = quat_multiply(rotations[:, index], bend)
    root = np.broadcast_to(body.bind_transforms[0, :3, 3], (frames, 3))
    return forward_kinematics(body, rotations, root)


def test_every_character_wears_the_look_and_it_skins_with_the_body(cast_stage):
    for character in cast_characters(DEFAULT_CAST, 0):
        body = character.body
        assert tuple(g.name for g in character.garments) == GARMENTS
        world = _posed(body)
        skinned_body = skin(body, world)
        for garment in character.garments:
            prim = cast_stage.GetPrimAtPath(f"/Shot/Cast/{character.name}/{garment.name}")
            binding = UsdSkel.BindingAPI(prim)
            assert binding.GetSkeletonRel().GetTargets() == [Sdf.Path(f"/Shot/Cast/{character.name}/Skel")]
            assert UsdGeom.Mesh(prim).GetDoubleSidedAttr().Get()
            faces = sum((len(ids) for _, ids in garment.parts), 0)
            assert faces == len(garment.faces)
            material, _ = UsdShade.MaterialBindingAPI(prim).ComputeBoundMaterial()
            subsets = UsdShade.MaterialBindingAPI(prim).GetMaterialBindSubsets()
            assert material or len(subsets) == len(garment.parts)
            posed = skin_points(body, world, garment.points, garment.skin_indices, garment.skin_weights)
            # Clothes, eyes and brows stay on the moving body: within 3 cm of the skinned skin
            # (the hair's crown and ponytail lie further out by design).
            if garment.name != "Hair":
                for frame in range(len(world)):
                    distance, _ = cKDTree(skinned_body[frame]).query(posed[frame])
                    assert distance.max() < 0.03, (character.name, garment.name, distance.max())


def test_garments_sit_outside_the_skin_and_cover_it():
    character = cast_characters(DEFAULT_CAST, 0)[0]
    body = character.body
    top = next(g for g in character.garments if g.name == "Top")
    # The top is the shirt region of the body, pushed out: each point is 3-25 mm from the skin.
    distance, _ = cKDTree(body.rest_vertices).query(top.points)
    assert 0.002 < np.median(distance) < 0.02 and distance.max() < 0.03
    hair = next(g for g in character.garments if g.name == "Hair")
    assert hair.points[:, 2].max() > body.rest_vertices[:, 2].max() + 0.005  # volume over the crown


def test_vertices_per_character_stay_cheap():
    for character in cast_characters(DEFAULT_CAST, 0):
        total = len(character.body.rest_vertices) + sum(len(g.points) for g in character.garments)
        assert total < 24_000, total


@pytest.mark.parametrize("style", HAIR_STYLES)
def test_every_hair_style_builds_and_can_be_chosen(style):
    character = Character.create("Jo", 1.0, 5, {"hair_style": style, "colour_hair": (0.5, 0.1, 0.05)})
    assert character.hair_style == style and character.palette["hair"] == (0.5, 0.1, 0.05)
    hair = character.garments[0]
    assert len(hair.faces) > 100 and (hair.skin_weights == 1.0).all()
    assert hair.parts[0][0].colour == (0.5, 0.1, 0.05)


def test_unknown_hair_style_is_a_cast_error():
    with pytest.raises(CastError, match="crop"):
        Character.create("Jo", 1.0, 5, {"hair_style": "mohawk"})


def test_styles_and_colours_vary_with_the_seed():
    characters = [Character.create(f"C{seed}", 0.5, seed) for seed in range(12)]
    assert len({c.hair_style for c in characters}) >= 3
    assert len({c.palette["hair"] for c in characters}) >= 3
    assert len({c.palette["iris"] for c in characters}) >= 3
    luminance = lambda colour: float(np.dot(colour, (0.2126, 0.7152, 0.0722)))  # noqa: E731
    # Hair stands off the skin and the top off the trousers (no all-beige mannequins).
    assert sum(abs(luminance(c.palette["hair"]) - luminance(c.palette["skin"])) >= 0.2 for c in characters) >= 11
    assert sum(np.linalg.norm(np.subtract(c.palette["shirt"], c.palette["trousers"])) >= 0.35
               for c in characters) >= 11


def test_read_body_is_the_body_under_the_look(cast_stage):
    for character in cast_characters(DEFAULT_CAST, 0):
        body = read_body(cast_stage, character.name)
        np.testing.assert_array_equal(body.rest_vertices, character.body.rest_vertices)
        np.testing.assert_array_equal(body.face_regions, character.body.face_regions)
        np.testing.assert_array_equal(body.marker_vertices, character.body.marker_vertices)


def test_look_overrides_on_the_shot_root_layer(tmp_path):
    path = tmp_path / "shot.usda"
    layer = Sdf.Layer.CreateNew(str(path))
    spec = Sdf.CreatePrimInLayer(layer, "/Shot/Cast/Amy")
    Sdf.AttributeSpec(spec, "crafter:hairStyle", Sdf.ValueTypeNames.Token).default = "bob"
    Sdf.AttributeSpec(spec, "crafter:color:shirt", Sdf.ValueTypeNames.Color3f).default = Gf.Vec3f(0.1, 0.2, 0.3)
    layer.Save()
    found = user_look_parameters(Shot(path))
    assert found["Amy"]["hair_style"] == "bob"
    np.testing.assert_allclose(found["Amy"]["colour_shirt"], (0.1, 0.2, 0.3), atol=1e-6)
    Sdf.AttributeSpec(spec, "crafter:color:hair", Sdf.ValueTypeNames.Color3f).default = Gf.Vec3f(2.0, 0.0, 0.0)
    layer.Save()
    with pytest.raises(CastError, match="crafter:color:hair"):
        user_look_parameters(Shot(path))
