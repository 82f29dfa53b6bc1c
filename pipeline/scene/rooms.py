"""Rooms: the scene's floor split into the places a writer names ("goes into the bedroom").

A room is a part of the floor joined to the rest only through narrow openings (doorways,
gaps in partition walls). The floor plan is the walkable grid with the furniture's own
footprints, grown by the agent radius up to the wall slabs, filled back in (a sofa stands in
its room; it does not split it). Eroding that plan by ``CORE_RADIUS_M`` cuts every opening
narrower than about a metre of wall-to-wall clearance; each piece left of at least
``MIN_CORE_M2`` is a room's core, and every cell of the plan belongs to the core it reaches
first over the plan (a doorway's cells split between its two rooms).

A room is named by what stands in it (:data:`CONTENTS`: a toilet or bath makes a bathroom,
a bed or wardrobe a bedroom, a sofa or TV a living room, a counter, fridge or oven a kitchen,
a table with chairs a dining room, a desk a study); a room with nothing but seats is a living
room, the entrance door's room with nothing in it the hall, and a one-room scene answers to
its own name too (the ``living_room`` preset is a living room). An open-plan room answers to
several words: each word of a room is a :class:`Place`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import binary_erosion, distance_transform_edt, label as connected_regions

from pipeline.scene.doors import is_door
from pipeline.scene.navmesh import WalkableGrid
from pipeline.scene.targets import box_distance, reachable_cells
from pipeline.scene.vocabulary import CLASS_WORDS, FLOOR_COVER_CLASSES, OTHER_THINGS, canonical_class, label_key

#: The plan is eroded by this radius to find rooms' cores: an opening narrower than twice it plus the
#: agent's two radii (wall to wall, about 1.0 m) joins no cores, metres.
CORE_RADIUS_M = 0.35
#: A core smaller than this (after erosion) is a nook of its neighbour, not a room, square metres.
MIN_CORE_M2 = 0.8
#: Classes one sits on upright: a table with one beside it is a dining table; a room with nothing else a sitting room.
SEATS = ("chair", "stool", "bench", "armchair")
#: A shell object no thicker than this (xy) is a wall slab the furniture's grown footprints stop at, metres.
WALL_SLAB_M = 0.5
#: A chair within this of a table's box makes it a dining table, metres.
DINING_CHAIR_M = 1.0
#: A standing spot in a room keeps this far from its openings into other rooms and from its doors: past
#: the doorway, not in it. Metres, from the opening's cells or the doorway's middle.
PAST_OPENING_M = 1.0
#: ... and has this much free floor around it (navmesh clearance, past the agent radius): not in a
#: corner, not against furniture. Metres.
ROOM_CLEARANCE_M = 0.3
#: One who comes into a room from the next starts this far (metres) out from its opening, in the next room.
OUTSIDE_OPENING_M = 0.9
#: In an open-plan room (several places over one region) a place's spots lie this near the objects that
#: name it: its kitchen by the counters, its living room by the sofa. Metres from their boxes.
ANCHOR_NEAR_M = 1.0
#: Where the places are authored (``<ROOMS_PATH>/<Place.name>``).
ROOMS_PATH = "/Shot/Scene/Rooms"
#: Words of an object's label that make it part of the room's shell, never its contents.
SHELL_WORDS = frozenset({"wall", "walls", "partition", "ceiling", "window", "floor", "door", "doorway", "divider"})
#: Room words (canonical, ``_`` joined) -> other words writers use for that room.
ROOM_WORDS: dict[str, tuple[str, ...]] = {
    "bedroom": ("bed_room", "master_bedroom", "guest_room", "guest_bedroom", "spare_room", "spare_bedroom"),
    "kitchen": ("kitchenette",),
    "living_room": ("lounge", "sitting_room", "front_room", "family_room", "living_area", "tv_room"),
    "dining_room": ("dining_area",),
    "bathroom": ("restroom", "washroom", "loo"),
    "hall": ("hallway", "corridor", "entrance_hall", "foyer", "entryway", "hall_way"),
    "study": ("office", "home_office"),
}
_ROOM_OF_WORD = {word: room for room, words in ROOM_WORDS.items() for word in (room, *words)}
#: Room word -> what in it says so: object classes or label words, in naming priority. A sink is a
#: kitchen's only where no bathroom fixture stands beside it; a table a dining room's only with chairs.
CONTENTS: tuple[tuple[str, frozenset[str]], ...] = (
    ("bathroom", frozenset({"toilet", "wc", "bath", "bathtub", "tub", "shower"})),
    ("bedroom", frozenset({"bed", "wardrobe", "nightstand"})),
    ("living_room", frozenset({"sofa", "tv", "television"})),
    ("kitchen", frozenset({"counter", "fridge", "stove", "oven", "cooker", "hob", "sink", "dishwasher",
                           "microwave"})),
    ("dining_room", frozenset({"table"})),
    ("study", frozenset({"desk"})),
)


@dataclass(frozen=True)
class Place:
    """One room word of one room: where "goes into the kitchen" goes.

    An open-plan room is several places over one region (its living room by the sofa, its kitchen by
    the counters); a closed room with a bed and a desk is a bedroom and a study.

    Attributes
    ----------
    name : str
        Prim name (``Bedroom``, ``Living_Room_2`` for a second living room).
    word : str
        The room word (``ROOM_WORDS`` key: ``"bedroom"``, ``"living_room"``).
    index : int
        The room's value in the region grid (:func:`split_floor`).
    anchors : tuple of str
        Names of the objects in the room that make it a ``word`` (empty for a scene's own name).
    """

    name: str
    word: str
    index: int
    anchors: tuple[str, ...] = ()


def room_word(phrase: str) -> str | None:
    """Return the room word a phrase names (``"the Lounge"`` -> ``"living_room"``), or None."""
    return _ROOM_OF_WORD.get(label_key(phrase))


def _is_shell(label: str) -> bool:
    """Return whether an object of ``label`` belongs to the room's shell (walls, doors, windows, floor)."""
    return bool(set(label_key(label).split("_")) & SHELL_WORDS) or is_door(label) \
        or canonical_class(label) in FLOOR_COVER_CLASSES


def _disk(radius_m: float, cell: float) -> np.ndarray:
    """Return a disk structuring element of ``radius_m`` on a grid of ``cell`` metres, (2r+1, 2r+1) bool."""
    r = max(1, int(round(radius_m / cell)))
    y, x = np.ogrid[-r:r + 1, -r:r + 1]
    return x * x + y * y <= r * r


def _box_cells(grid: WalkableGrid, bounds: np.ndarray) -> np.ndarray:
    """Return the cells whose centres lie in a box's xy footprint, (nx, ny) bool.

    ``bounds`` : (2, 3) float, metres.
    """
    inside = np.zeros(grid.walkable.shape, dtype=bool)
    low = np.clip(np.ceil((bounds[0, :2] - grid.origin) / grid.cell - 1e-9).astype(int), 0, inside.shape)
    high = np.clip(np.floor((bounds[1, :2] - grid.origin) / grid.cell + 1e-9).astype(int) + 1, 0, inside.shape)
    inside[low[0]:high[0], low[1]:high[1]] = True
    return inside


def floor_plan(grid: WalkableGrid, objects) -> np.ndarray:
    """Return the room floor: walkable cells and the footprints of the furniture standing on it.

    Each footprint is grown by the agent radius, which covers the ring the walkable grid keeps off
    the furniture, but not over a wall slab (a shell object at most ``WALL_SLAB_M`` thick): two
    pieces of furniture against the two faces of a partition do not join its rooms.

    Parameters
    ----------
    grid : WalkableGrid
    objects : sequence of ObjectInfo
        The object table; shell objects (:func:`_is_shell`) are not filled in.

    Returns
    -------
    plan : (nx, ny) bool
    """
    furniture = np.zeros(grid.walkable.shape, dtype=bool)
    slabs = np.zeros(grid.walkable.shape, dtype=bool)
    grow = np.array([[-grid.agent_radius] * 2 + [0.0], [grid.agent_radius] * 2 + [0.0]])
    for obj in objects:
        bounds = np.asarray(obj.bounds, dtype=float)
        if not _is_shell(obj.label):
            furniture |= _box_cells(grid, bounds + grow)
        elif np.min(bounds[1, :2] - bounds[0, :2]) <= WALL_SLAB_M:
            slabs |= _box_cells(grid, bounds)
    return grid.walkable | (furniture & ~slabs)


def split_floor(grid: WalkableGrid, objects) -> np.ndarray:
    """Return each floor cell's room index, (nx, ny) int16, -1 off the floor plan.

    Cores are the pieces of the plan eroded by ``CORE_RADIUS_M`` of at least ``MIN_CORE_M2``
    (numbered by their first cell, so the same scene numbers them alike); every plan cell takes
    the core it reaches first, growing one cell at a time over the plan (4-connected). A plan
    with no such core is one room.
    """
    plan = floor_plan(grid, objects)
    cores, count = connected_regions(binary_erosion(np.pad(plan, 1), structure=_disk(CORE_RADIUS_M, grid.cell))
                                     [1:-1, 1:-1])
    sizes = np.bincount(cores.ravel(), minlength=count + 1) * grid.cell ** 2
    kept = [k for k in range(1, count + 1) if sizes[k] >= MIN_CORE_M2]
    regions = np.full(plan.shape, -1, dtype=np.int16)
    if not kept:
        regions[plan] = 0
        return regions
    for index, core in enumerate(kept):
        regions[cores == core] = index
    while True:
        grown = regions.copy()
        for axis, step in ((0, 1), (0, -1), (1, 1), (1, -1)):
            shifted = np.roll(regions, step, axis=axis)
            edge = [slice(None)] * 2
            edge[axis] = 0 if step == 1 else -1
            shifted[tuple(edge)] = -1
            take = plan & (grown < 0) & (shifted >= 0)
            grown[take] = shifted[take]
        if np.array_equal(grown, regions):
            return regions
        regions = grown


def _contents_words(objects, chairs) -> list[tuple[str, tuple[str, ...]]]:
    """Return (room word, object names) for what stands in one room, in :data:`CONTENTS` order.

    ``objects`` : the ObjectInfo rows in the room; ``chairs`` : the chair, stool and bench rows of the scene.
    """
    def marks(obj, things):
        # by class; by a word of the name only for a class the vocabulary does not know, and not for a
        # thing named after what it belongs to ("Desk_Lamp", "TV_Cabinet": OTHER_THINGS)
        found, words = canonical_class(obj.label), label_key(obj.label).split("_")
        return found in things or found not in CLASS_WORDS and words[-1] not in OTHER_THINGS and bool(
            set(words) & things)

    bathroom = any(marks(obj, CONTENTS[0][1]) for obj in objects)
    found = []
    for word, things in CONTENTS:
        names = [obj.name for obj in objects if marks(obj, things)
                 and not (word == "kitchen" and bathroom and "sink" in label_key(obj.label).split("_"))
                 and not (word == "dining_room" and not _has_chairs(obj, chairs))]
        if names:
            found.append((word, tuple(names)))
    return found


def _bounds(obj) -> np.ndarray:
    """Return an object's world box, (2, 3) float metres (an ``ObjectInfo``'s, or a ``SceneObject``'s measured)."""
    return np.asarray(obj.bounds if hasattr(obj, "bounds") else obj.world_bounds(), dtype=float)


def _has_chairs(table, chairs) -> bool:
    """Return whether a chair's box lies within ``DINING_CHAIR_M`` of the table's (xy)."""
    low, high = _bounds(table)[:, :2]
    for chair in chairs:
        c_low, c_high = _bounds(chair)[:, :2]
        gap = np.maximum(0.0, np.maximum(low - c_high, c_low - high))
        if float(np.hypot(*gap)) <= DINING_CHAIR_M:
            return True
    return False


def region_of(regions: np.ndarray, grid: WalkableGrid, bounds: np.ndarray) -> int:
    """Return the room index most of an object's footprint ``bounds`` (2, 3) lies in, -1 when none."""
    found = regions[_box_cells(grid, np.asarray(bounds, dtype=float))]
    found = found[found >= 0]
    if len(found):
        return int(np.bincount(found).argmax())
    return int(_regions_at(regions, grid, np.asarray(bounds, dtype=float)[:, :2].mean(axis=0)[None])[0])


def _regions_at(regions: np.ndarray, grid: WalkableGrid, xy: np.ndarray) -> np.ndarray:
    """Return the room index under each point ``xy`` (n, 2) metres, (n,) int, -1 off the floor plan."""
    cells = grid.world_to_cell(np.asarray(xy, dtype=float))
    inside = np.all((cells >= 0) & (cells < regions.shape), axis=1)
    found = np.full(len(cells), -1, dtype=int)
    found[inside] = regions[cells[inside, 0], cells[inside, 1]]
    return found


def name_places(contents: list[list], entrances: set[int], scene_name: str = "") -> list[Place]:
    """Return the places of a scene's rooms, named by what stands in them (module docstring).

    Parameters
    ----------
    contents : list of list of ObjectInfo
        For each room index, the objects standing in it (shell objects left out).
    entrances : set of int
        Room indices an outside door opens into.
    scene_name : str
        The preset's or file's name: a one-room scene answers to it when it is a room word.

    Returns
    -------
    list of Place
        Room by room, each room's words in :data:`CONTENTS` order (a one-room scene's own name first).
    """
    chairs = [obj for objects in contents for obj in objects if canonical_class(obj.label) in SEATS]
    own = room_word(scene_name) if scene_name else None
    places, taken = [], set()
    for index, objects in enumerate(contents):
        anchors = _contents_words(objects, chairs)
        if len(contents) == 1 and own:
            anchors = [(own, dict(anchors).get(own, ())), *[(w, names) for w, names in anchors if w != own]]
        if not anchors:
            # somewhere to sit and nothing else: a sitting room; bare by the front door: the hall
            seats = tuple(obj.name for obj in objects if canonical_class(obj.label) in SEATS)
            anchors = [("living_room", seats)] if seats else [("hall", ())] if index in entrances else []
        for word, names in anchors:
            base = "_".join(part.capitalize() for part in word.split("_"))
            name, n = base, 1
            while name in taken:
                n += 1
                name = f"{base}_{n}"
            taken.add(name)
            places.append(Place(name, word, index, tuple(names)))
    return places


def scene_places(grid: WalkableGrid, objects, scene_name: str = "") -> tuple[np.ndarray, list[Place]]:
    """Return the region grid (:func:`split_floor`) and the places (:func:`name_places`) of a scene.

    Parameters
    ----------
    grid : WalkableGrid
    objects : sequence of ObjectInfo
        The object table (doors carry their ``doorway``).
    scene_name : str
        The preset's or file's name.

    Returns
    -------
    regions : (nx, ny) int16
    places : list of Place
    """
    regions = split_floor(grid, objects)
    contents: list[list] = [[] for _ in range(int(regions.max()) + 1)]
    for obj in objects:
        if not _is_shell(obj.label) and (index := region_of(regions, grid, obj.bounds)) >= 0:
            contents[index].append(obj)
    entrances = set()
    for obj in objects:
        if obj.doorway is not None and obj.doorway.outer:
            cell = grid.world_to_cell(np.asarray(obj.doorway.front)[None])[0]
            if np.all((cell >= 0) & (cell < regions.shape)) and regions[cell[0], cell[1]] >= 0:
                entrances.add(int(regions[cell[0], cell[1]]))
    return regions, name_places(contents, entrances, scene_name)


def one_room_places(objects, scene_name: str = "") -> list[Place]:
    """Return the places of a scene known to be one room (a preset), without its grids.

    ``objects`` : the room's objects (``SceneObject`` or ``ObjectInfo``, anything with ``name``, ``label``
    and ``bounds`` or ``world_bounds()``); the same words :func:`scene_places` gives a one-room scene.
    """
    kept = [obj for obj in objects if not _is_shell(obj.label)]
    outer = any(getattr(obj, "doorway", None) is not None and obj.doorway.outer for obj in objects)
    return name_places([kept], {0} if outer else set(), scene_name)


def place_bounds(regions: np.ndarray, grid: WalkableGrid, index: int) -> np.ndarray:
    """Return the box of a room's cells, (2, 3) float metres (z 0 to 0: a place on the floor)."""
    cells = grid.cell_to_world(np.argwhere(regions == index))
    half = grid.cell / 2
    return np.array([[*(cells.min(axis=0) - half), 0.0], [*(cells.max(axis=0) + half), 0.0]])


def _openings(regions: np.ndarray, index: int) -> np.ndarray:
    """Return the cells of room ``index`` beside a cell of another room (its openings), (nx, ny) bool."""
    own = regions == index
    other = (regions >= 0) & ~own
    beside = np.zeros_like(own)
    beside[1:] |= other[:-1]
    beside[:-1] |= other[1:]
    beside[:, 1:] |= other[:, :-1]
    beside[:, :-1] |= other[:, 1:]
    return own & beside


def place_spots(scene, place: Place, start_xy: np.ndarray | None = None) -> np.ndarray:
    """Return where one stands in a place: walkable cells of its room, (n, 2) metres, n possibly 0.

    Cells of the room reachable from ``start_xy`` (any when None), ``PAST_OPENING_M`` from its
    openings into other rooms and from its doors' middles, with ``ROOM_CLEARANCE_M`` of navmesh
    clearance, and in an open-plan room within ``ANCHOR_NEAR_M`` of the objects that name the place.
    Where no cell meets all of these, the clearance is halved, then the distance from openings and
    doors, then the anchors' nearness (the room's cells nearest them), before any cell of the room.

    Parameters
    ----------
    scene : SceneGrid
        With ``regions`` (:func:`split_floor`) and the object table.
    place : Place
    start_xy : (2,) float, optional
        Where the walker stands, metres.
    """
    grid, regions = scene.walkable, scene.regions
    inside = (regions == place.index) & grid.walkable & reachable_cells(grid, start_xy)
    cells = grid.cell_to_world(np.argwhere(inside))
    if not len(cells):
        return cells
    clearance = grid.clearance()[inside]
    openings = _openings(regions, place.index)
    from_openings = (distance_transform_edt(~openings, sampling=grid.cell)[inside] if openings.any()
                     else np.full(len(cells), np.inf))
    doors = [obj.doorway.centre for obj in scene.objects if obj.doorway is not None]
    from_doors = (np.linalg.norm(cells[:, None] - np.asarray(doors)[None], axis=-1).min(axis=1) if doors
                  else np.full(len(cells), np.inf))
    past = np.minimum(from_openings, from_doors)
    shared = sum(1 for other in scene.places if other.place.index == place.index) > 1
    anchors = [obj.bounds for obj in scene.objects if obj.name in place.anchors] if shared else []
    near = (np.min([box_distance(cells, bounds) for bounds in anchors], axis=0) if anchors
            else np.zeros(len(cells)))
    for room_m, past_m, near_m in ((ROOM_CLEARANCE_M, PAST_OPENING_M, ANCHOR_NEAR_M),
                                   (ROOM_CLEARANCE_M / 2, PAST_OPENING_M, ANCHOR_NEAR_M),
                                   (ROOM_CLEARANCE_M / 2, PAST_OPENING_M / 2, ANCHOR_NEAR_M),
                                   (ROOM_CLEARANCE_M / 2, PAST_OPENING_M / 2, near.min() + ANCHOR_NEAR_M)):
        keep = (clearance >= room_m) & (past >= past_m) & (near <= near_m)
        if keep.any():
            return cells[keep]
    return cells



def place_middle(scene, place: Place) -> np.ndarray:
    """Return what one standing in a place faces, (2,) metres: in an open-plan room the middle of the
    objects that name the place (its kitchen's counters), else the middle of its room's open floor (cells
    with ``ROOM_CLEARANCE_M`` of clearance; all its cells when none has)."""
    shared = sum(1 for other in scene.places if other.place.index == place.index) > 1
    anchors = [obj.bounds for obj in scene.objects if obj.name in place.anchors] if shared else []
    if anchors:
        return np.mean([np.asarray(bounds)[:, :2].mean(axis=0) for bounds in anchors], axis=0)
    grid = scene.walkable
    inside = (scene.regions == place.index) & grid.walkable
    open_floor = inside & (grid.clearance() >= ROOM_CLEARANCE_M)
    return grid.cell_to_world(np.argwhere(open_floor if open_floor.any() else inside)).mean(axis=0)


def room_at(scene, xy: np.ndarray) -> int:
    """Return the index of the room a point (2,) metres lies in, -1 off the floor plan or without rooms."""
    if scene.regions is None:
        return -1
    return int(_regions_at(scene.regions, scene.walkable, np.asarray(xy, dtype=float)[None])[0])


def outside_room(scene, spots: np.ndarray, place: Place) -> np.ndarray:
    """Return the spots (n, 2) metres that lie outside a place's room (all of them when none does): one
    who first walks into a room sets off from another."""
    if scene.regions is None:
        return spots
    outside = _regions_at(scene.regions, scene.walkable, spots) != place.index
    return spots[outside] if outside.any() else spots


def outside_opening(scene, place: Place) -> tuple[np.ndarray, np.ndarray] | None:
    """Return where one stands to come into a place's room from the next one, and the opening's middle.

    In front of the room's widest opening on the far side: the walkable cell of another room nearest
    to the point ``OUTSIDE_OPENING_M`` out from the opening's middle, straight out (towards the far
    side's floor beside the opening); None when the room has no opening into another.

    Returns
    -------
    xy : (2,) float64
        The start, metres.
    opening : (2,) float64
        The middle of the opening's cells on the room's side, metres (the start faces it).
    """
    grid, regions = scene.walkable, scene.regions
    own = _openings(regions, place.index)
    if not own.any():
        return None
    parts, _ = connected_regions(own, structure=np.ones((3, 3), dtype=bool))
    widest = 1 + int(np.argmax(np.bincount(parts.ravel())[1:]))
    middle = grid.cell_to_world(np.argwhere(parts == widest)).mean(axis=0)
    others = grid.cell_to_world(np.argwhere(grid.walkable & (regions >= 0) & (regions != place.index)))
    if not len(others):
        return None
    beside = others[np.linalg.norm(others - middle, axis=1) <= 2 * grid.cell + grid.agent_radius]
    out = (beside.mean(axis=0) if len(beside) else others[np.argmin(np.linalg.norm(others - middle, axis=1))]) - middle
    aim = middle + out / max(float(np.linalg.norm(out)), 1e-9) * OUTSIDE_OPENING_M
    return others[np.argmin(np.linalg.norm(others - aim, axis=1))], middle
