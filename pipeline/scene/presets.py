"""The embedded default scenes: furnished sitcom rooms built from the CC0 furniture library.

Furniture stands against the walls and faces the open middle, leaving walkways of at least
0.8 m between the door, the seats and the window. Without the Debian furniture package the
same layout is built from procedural boxes of the same sizes, and ``Room.notes`` says so.
"""
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.errors import SceneError
from pipeline.scene import furniture, procedural
from pipeline.scene.affordance import seat_surface
from pipeline.scene.doors import Doorway
from pipeline.scene.procedural import CEILING_HEIGHT_M, Opening
from pipeline.scene.room import Affordance, Light, Room, SceneObject, pose_matrix

HDRI_PATH = Path("/usr/share/blender/datafiles/studiolights/world/interior.exr")
HDRI_LICENSE = "CC0-1.0 (Greg Zaal, Blender studio lights)"
LAMP_HEIGHT_M = 1.7
DOOR_HEIGHT_M = 2.1


@dataclass(frozen=True)
class Placement:
    """One piece of furniture in a preset.

    Parameters
    ----------
    name : str
        Prim name (``Sofa``, ``Chair_01``).
    label : str
        Class token.
    item_id : str or None
        Sweet Home 3D catalog id; None for procedural-only items (the floor lamp).
    size_m : (3,) float
        Width, depth, height in metres: the catalog size unless the item is resized.
    seat_height_m : float or None
        The catalog ``dropOnTopElevation`` for seats and beds.
    x, y : float
        World position of the footprint centre, metres.
    yaw_deg : float
        Rotation about +Z; 0 faces -Y.
    kinds : tuple of str
        Affordance kinds; empty for furniture nobody sits on.
    z : float
        Elevation of the bottom (a TV on its stand), metres.
    """

    name: str
    label: str
    item_id: str | None
    size_m: tuple[float, float, float]
    seat_height_m: float | None
    x: float
    y: float
    yaw_deg: float = 0.0
    kinds: tuple[str, ...] = ()
    z: float = 0.0


@dataclass(frozen=True)
class Layout:
    """A preset: interior size, openings, furniture and ceiling lights.

    Parameters
    ----------
    bounds : (2, 3) tuple
        Interior ``[[xmin, ymin, 0], [xmax, ymax, ceiling]]``, metres.
    door, window : Opening
    placements : tuple of Placement
    ceiling_lights : tuple of (x, y)
        Centres of the 1 x 1 m ceiling rect lights.
    """

    bounds: tuple
    door: Opening
    window: Opening
    placements: tuple[Placement, ...]
    ceiling_lights: tuple[tuple[float, float], ...]


# Catalog sizes (W, D, H m) and seat heights, copied from BlendSwap-CC-0 so the procedural
# fallback matches; tests check them against the installed catalog.
COUCH = ((2.074, 0.876, 0.856), 0.48)
SOFA2 = ((1.669, 0.747, 0.848), 0.44)
ARMCHAIR2 = ((0.953, 0.833, 0.783), 0.392)
CHAIR = ((0.513, 0.531, 0.8), 0.51)
BED1 = ((1.407, 2.08, 0.955), 0.652)
BEDSIDE_TABLE = (0.4855, 0.481, 0.454)
WARDROBE = (2.0, 0.66, 2.364)
DESK = (1.393, 0.543, 1.054)
BOOKCASE = (0.919, 0.365, 1.472)
LED_TV = (0.775, 0.142, 0.508)
DECORATIVE_PLANT = (0.559, 0.602, 1.031)
TABLE_WITH_TABLECLOTH = (0.803, 0.812, 0.75)
# Resized items: a dining table as a coffee table, shelves as a TV bench, an island
# extension stretched into a bar counter.
COFFEE_TABLE = (1.0, 0.6, 0.45)
TV_STAND = (1.2, 0.4, 0.5)
COUNTER = (0.6, 2.0, 0.95)
LAMP = (0.4, 0.4, LAMP_HEIGHT_M)


def _seat(name, label, spec, x, y, yaw, kinds=("sit",)):
    """Return a Placement for a seat from its ``(size, seat height)`` catalog spec."""
    size, seat = spec
    item_id = {COUCH: "couch", SOFA2: "sofa2", ARMCHAIR2: "armchair2", CHAIR: "chair",
               BED1: "bed1"}[spec]
    return Placement(name, label, item_id, size, seat, x, y, yaw, kinds)


def _living_room() -> Layout:
    """Return the 6 x 5 m living room: sofa facing the TV, armchair, coffee table."""
    return Layout(
        bounds=((-3.0, -2.5, 0.0), (3.0, 2.5, CEILING_HEIGHT_M)),
        door=Opening("east", -1.5, 0.9, 0.0, DOOR_HEIGHT_M),
        window=Opening("west", -1.3, 1.2, 0.9, 2.1),
        placements=(
            _seat("Sofa", "sofa", COUCH, 0.0, 2.5 - 0.05 - 0.438, 0.0),
            _seat("Armchair", "armchair", ARMCHAIR2, -2.3, 0.1, 90.0),
            Placement("CoffeeTable", "coffee_table", "table", COFFEE_TABLE, None, 0.0, 0.2),
            Placement("TV_Stand", "tv_stand", "shelves", TV_STAND, None, 0.0, -2.25, 180.0),
            Placement("TV", "tv", "led_tv", LED_TV, None, 0.0, -2.3, 180.0, z=TV_STAND[2]),
            Placement("Bookshelf", "bookshelf", "bookcase", BOOKCASE, None, 3.0 - 0.05 - 0.183,
                      1.3, -90.0),
            Placement("Plant", "plant", "decorativePlant", DECORATIVE_PLANT, None, -2.55, 2.1),
            Placement("Lamp", "lamp", None, LAMP, None, 1.45, 2.15),
        ),
        ceiling_lights=((-1.2, 0.5), (1.2, 0.5)),
    )


def _bedroom() -> Layout:
    """Return the 5 x 4 m bedroom: bed between nightstands, wardrobe, desk with chair."""
    bed_x, bed_y = 0.3, 2.0 - 0.05 - 1.04
    nightstand_dx = 1.407 / 2 + 0.03 + BEDSIDE_TABLE[0] / 2
    return Layout(
        bounds=((-2.5, -2.0, 0.0), (2.5, 2.0, CEILING_HEIGHT_M)),
        door=Opening("south", -1.5, 0.9, 0.0, DOOR_HEIGHT_M),
        window=Opening("east", 1.0, 1.2, 0.9, 2.1),
        placements=(
            _seat("Bed", "bed", BED1, bed_x, bed_y, 0.0, kinds=("sit", "lie")),
            Placement("Nightstand_01", "nightstand", "bedsideTable2", BEDSIDE_TABLE, None,
                      bed_x - nightstand_dx, 2.0 - 0.05 - 0.24),
            Placement("Nightstand_02", "nightstand", "bedsideTable2", BEDSIDE_TABLE, None,
                      bed_x + nightstand_dx, 2.0 - 0.05 - 0.24),
            Placement("Wardrobe", "wardrobe", "wardrobeWithSlidingDoors", WARDROBE, None,
                      -2.5 + 0.05 + 0.33, 0.0, 90.0),
            Placement("Desk", "desk", "desk", DESK, None, 2.5 - 0.05 - 0.272, -1.1, -90.0),
            _seat("Chair", "chair", CHAIR, 1.5, -1.2, -135.0),
        ),
        ceiling_lights=((0.0, 0.0),),
    )


def _cafe() -> Layout:
    """Return the 8 x 6 m cafe: bar counter, sofa, two tables with two chairs each."""
    tables = ((-2.2, -0.2), (1.3, -0.6))
    placements = [
        Placement("Counter", "counter", "islandExtension", COUNTER, None, 2.0, 1.8, 90.0),
        _seat("Sofa", "sofa", SOFA2, -2.2, 3.0 - 0.05 - 0.374, 0.0),
        Placement("Plant", "plant", "decorativePlant", DECORATIVE_PLANT, None, -3.6, -2.6),
    ]
    for number, (tx, ty) in enumerate(tables, start=1):
        placements.append(Placement(f"Table_{number:02d}", "table", "tableWithTablecloth",
                                    TABLE_WITH_TABLECLOTH, None, tx, ty))
        # Chairs beside the table, turned towards the room rather than tucked under it,
        # so a person can approach them from the front.
        for side, yaw in ((-1, 25.0), (1, -25.0)):
            index = 2 * number - 1 + (side > 0)
            placements.append(_seat(f"Chair_{index:02d}", "chair", CHAIR,
                                    tx + side * 0.75, ty + 0.15, yaw))
    return Layout(
        bounds=((-4.0, -3.0, 0.0), (4.0, 3.0, CEILING_HEIGHT_M)),
        door=Opening("south", 2.5, 0.9, 0.0, DOOR_HEIGHT_M),
        window=Opening("west", 0.8, 1.4, 0.9, 2.1),
        placements=tuple(placements),
        ceiling_lights=((-2.0, 0.0), (2.0, 0.0)),
    )


_LAYOUTS = {"living_room": _living_room, "bedroom": _bedroom, "cafe": _cafe}
PRESETS = tuple(_LAYOUTS)


def _furniture_object(placement: Placement, use_library: bool, library: Path) -> SceneObject:
    """Return the SceneObject for one placement, catalog model or procedural boxes."""
    transform = pose_matrix(placement.x, placement.y, placement.yaw_deg, placement.z)
    if placement.item_id is not None and use_library:
        parts = furniture.load_item(placement.item_id, placement.size_m, library)
        source = f"{library.name}#{placement.item_id}"
        license_ = furniture.LIBRARY_LICENSE
    else:
        parts = procedural.furniture_parts(placement.label, placement.size_m, placement.seat_height_m)
        source, license_ = "procedural", "CC0-1.0"
    obj = SceneObject(placement.name, placement.label, parts, transform, None, source, license_)
    if placement.kinds:
        obj.affordance = _preset_affordance(obj, placement)
    return obj


def _preset_affordance(obj: SceneObject, placement: Placement) -> Affordance:
    """Return the catalog seat height, the measured seat-top polygon and the object's front."""
    height = placement.seat_height_m
    surface = seat_surface(obj.world_meshes(), height)
    if surface is None:
        # No top surface at the catalog height: the front 60 % of the footprint.
        w, d, _ = placement.size_m
        local = np.array([[-w / 2, -d / 2, height], [w / 2, -d / 2, height],
                          [w / 2, 0.1 * d, height], [-w / 2, 0.1 * d, height]])
        surface = local @ obj.transform[:3, :3].T + obj.transform[:3, 3]
    facing = obj.transform[:3, :3] @ np.array([0.0, -1.0, 0.0])
    return Affordance(placement.kinds, float(height), surface, facing / np.linalg.norm(facing))


def _opening_object(name: str, label: str, opening: Opening, bounds: np.ndarray) -> SceneObject:
    """Return the door or window SceneObject sitting in ``opening``.

    The door stands open (its leaf swung outward, outside the room) and knows its doorway:
    characters come in and go out through it.
    """
    transform = procedural.opening_transform(opening, bounds)
    if label != "door":
        parts = procedural.window_parts(opening.width_m, opening.bottom_m, opening.top_m)
        return SceneObject(name, label, parts, transform)
    parts = procedural.door_parts(opening.width_m, opening.top_m, open_outward=True)
    inward = transform[:2, :2] @ np.array([0.0, -1.0])
    doorway = Doorway(prim_path=name, centre=transform[:2, 3].copy(), inward=inward,
                      width_m=opening.width_m - 2 * procedural.DOOR_FRAME_M,
                      depth_m=procedural.WALL_THICKNESS_M, open=True, outer=True)
    return SceneObject(name, label, parts, transform, doorway=doorway)


def _lights(layout: Layout, lamp: Placement | None, hdri: Path, notes: list[str]) -> list[Light]:
    """Return the dome light, the ceiling rect lights and the lamp's sphere light."""
    warm = np.array([1.0, 0.9, 0.78])
    if hdri.is_file():
        dome = Light("Dome", "dome", np.eye(4), 0.6, np.ones(3), np.zeros(2), str(hdri))
    else:
        notes.append(f"{hdri} not found (install blender-data): dome light uses a neutral colour")
        dome = Light("Dome", "dome", np.eye(4), 0.6, np.array([0.8, 0.8, 0.8]), np.zeros(2), None)
    lights = [dome]
    for number, (x, y) in enumerate(layout.ceiling_lights, start=1):
        # A rect light emits along its local -Z: just under the ceiling it shines down.
        lights.append(Light(f"Ceiling_{number:02d}", "rect",
                            pose_matrix(x, y, 0.0, layout.bounds[1][2] - 0.01),
                            12.0, warm, np.array([1.0, 1.0])))
    if lamp is not None:
        lights.append(Light("Lamp_Bulb", "sphere",
                            pose_matrix(lamp.x, lamp.y, 0.0, procedural.lamp_bulb_z(LAMP_HEIGHT_M)),
                            40.0, warm, np.array([0.05, 0.05])))
    return lights


def build_preset(name: str, library: Path = furniture.LIBRARY_PATH, hdri: Path = HDRI_PATH) -> Room:
    """Return the furnished preset room ``name`` (one of ``PRESETS``).

    Parameters
    ----------
    name : str
        ``"living_room"``, ``"bedroom"`` or ``"cafe"``.
    library : Path
        The Sweet Home 3D CC0 furniture zip; when missing, procedural furniture of the same
        sizes is used and ``Room.notes`` says so.
    hdri : Path
        The dome light's lat-long HDRI; when missing, a neutral dome and a note.

    Returns
    -------
    Room
        Deterministic: the same name gives the same arrays.

    Raises
    ------
    SceneError
        ``name`` is not a preset.
    """
    if name not in _LAYOUTS:
        raise SceneError(f"unknown scene preset {name!r}; expected one of {', '.join(PRESETS)} "
                         "or a scene file path", where=name)
    layout = _LAYOUTS[name]()
    bounds = np.array(layout.bounds, dtype=np.float64)
    notes = []
    use_library = furniture.library_available(library)
    if not use_library:
        notes.append(f"sweethome3d-furniture not installed ({library} missing): procedural "
                     "furniture used; install it with 'apt-get install sweethome3d-furniture'")
    objects = procedural.room_shell(bounds, [layout.door, layout.window])
    objects.append(_opening_object("Door", "door", layout.door, bounds))
    objects.append(_opening_object("Window", "window", layout.window, bounds))
    objects.extend(_furniture_object(p, use_library, library) for p in layout.placements)
    lamp = next((p for p in layout.placements if p.label == "lamp"), None)
    return Room(name=name, objects=objects, lights=_lights(layout, lamp, hdri, notes),
                bounds=bounds, notes=notes)
