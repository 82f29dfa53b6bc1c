"""The CC0 furniture library: catalog parsing, Sweet Home 3D normalisation, resizing."""
import numpy as np
import pytest

from pipeline.errors import SceneError
from pipeline.scene import furniture, presets

pytestmark = pytest.mark.skipif(not furniture.library_available(),
                                reason="Debian sweethome3d-furniture not installed")

USED_ITEMS = ["couch", "sofa2", "armchair2", "chair", "bed1", "bedsideTable2",
              "wardrobeWithSlidingDoors", "desk", "bookcase", "led_tv", "decorativePlant",
              "tableWithTablecloth", "table", "shelves", "islandExtension"]


def test_catalog_excludes_cc_by_items():
    items = furniture.read_catalog()
    assert len(items) == 173
    assert "winchesterArmchair" not in items and "winchesterSofa" not in items
    assert items["couch"].size_m == pytest.approx((2.074, 0.876, 0.856))
    assert items["couch"].seat_height_m == pytest.approx(0.48)
    assert items["led_tv"].seat_height_m is None  # dropOnTopElevation -1 means "none"


def test_preset_size_constants_match_catalog():
    items = furniture.read_catalog()
    for spec, item_id in [(presets.COUCH, "couch"), (presets.SOFA2, "sofa2"),
                          (presets.ARMCHAIR2, "armchair2"), (presets.CHAIR, "chair"),
                          (presets.BED1, "bed1")]:
        assert spec[0] == pytest.approx(items[item_id].size_m, abs=1e-9)
        assert spec[1] == pytest.approx(items[item_id].seat_height_m, abs=1e-9)
    for size, item_id in [(presets.BEDSIDE_TABLE, "bedsideTable2"), (presets.WARDROBE, "wardrobeWithSlidingDoors"),
                          (presets.DESK, "desk"), (presets.BOOKCASE, "bookcase"), (presets.LED_TV, "led_tv"),
                          (presets.DECORATIVE_PLANT, "decorativePlant"),
                          (presets.TABLE_WITH_TABLECLOTH, "tableWithTablecloth")]:
        assert size == pytest.approx(items[item_id].size_m, abs=1e-9)


@pytest.mark.parametrize("item_id", USED_ITEMS)
def test_normalised_bounds_match_catalog_size(item_id):
    parts = furniture.load_item(item_id)
    points = np.concatenate([part.vertices for part in parts])
    width, depth, height = furniture.catalog_item(item_id).size_m
    assert points.max(axis=0) - points.min(axis=0) == pytest.approx([width, depth, height], abs=1e-3)
    # Footprint centred, bottom on the floor.
    assert (points.max(axis=0)[:2] + points.min(axis=0)[:2]) / 2 == pytest.approx([0, 0], abs=1e-3)
    assert points[:, 2].min() == pytest.approx(0.0, abs=1e-4)
    for part in parts:
        assert part.faces.dtype == np.int32 and part.faces.max() < len(part.vertices)
        assert part.uvs is None or part.uvs.shape == (len(part.vertices), 2)


@pytest.mark.parametrize("item_id", ["couch", "armchair2", "chair", "bed1"])
def test_front_faces_minus_y(item_id):
    # The backrest (or headboard) is the tall part: it must be at the back, +Y.
    points = np.concatenate([part.vertices for part in furniture.load_item(item_id)])
    top = points[points[:, 2] > 0.8 * points[:, 2].max()]
    assert top[:, 1].mean() > 0.05


def test_resize_to_other_dimensions():
    parts = furniture.load_item("table", (1.0, 0.6, 0.45))
    points = np.concatenate([part.vertices for part in parts])
    assert points.max(axis=0) - points.min(axis=0) == pytest.approx([1.0, 0.6, 0.45], abs=1e-3)


def test_mtl_textures_are_read():
    parts = furniture.load_item("chair")
    textured = [part for part in parts if part.material.texture is not None]
    assert textured, "chair.mtl names wood.jpg and tecido.jpg"
    assert textured[0].material.texture[:2] == b"\xff\xd8"  # JPEG magic
    assert textured[0].uvs is not None


def test_unknown_item_is_a_scene_error():
    with pytest.raises(SceneError, match="no furniture item"):
        furniture.load_item("couchh")
