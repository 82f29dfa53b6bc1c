"""SceneGrid (DESIGN §4): the walkable grid, the SDF and the object table of one scene."""
import time
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from pipeline.errors import SceneError
from pipeline.scene.doors import Doorway, clear_thresholds, infer_doorway, is_door
from pipeline.scene.rooms import ROOMS_PATH, Place, place_bounds, scene_places
from pipeline.scene.navmesh import WalkableGrid, bake_walkable, floor_raster
from pipeline.scene.sdf import SdfGrid, bake_sdf
from pipeline.scene.vocabulary import FLOOR_COVER_CLASSES, canonical_class
from pipeline.scene.voxel import crop_to_box

# Labels whose meshes enclose the room: solid across their thickness, never filled whole.
SHELL_LABELS = frozenset({"wall", "walls", "ceiling"})
# The grids reach past the room: into the walls, and 0.25 m below the floor so that a
# foot or body below z = 0 reads as inside the floor slab (as upstream's 0.5 m slab).
GRID_MARGIN_M = np.array([[-0.15, -0.15, -0.25], [0.15, 0.15, 0.1]])
# People and cameras stand taller than an open scene's furniture: keep them in the grid.
MIN_GRID_TOP_M = 2.6
# Triangles reaching past the grid box are cut to at most this long (their sampling cost stays near the box's).
CROP_EDGE_M = 0.5


Mesh = tuple[np.ndarray, np.ndarray]


@dataclass
class ObjectInfo:
    """One scene object as the modules see it.

    Attributes
    ----------
    name : str
        Prim name.
    label : str
        Semantic class ("sofa", "floor", ...).
    prim_path : str
        Path of the object's prim in the shot.
    bounds : (2, 3) float64
        World-space box, metres.
    affordance : dict or None
        Seat surface, height, facing where sittable/lieable.
    doorway : Doorway or None
        For doors: the opening, its room side and whether it is open (:mod:`pipeline.scene.doors`).
    place : pipeline.scene.rooms.Place or None
        For a room's place (``/Shot/Scene/Rooms/<Name>``, label its room word, bounds its room's box):
        which room and what names it (:mod:`pipeline.scene.rooms`).
    """

    name: str
    label: str
    prim_path: str
    bounds: np.ndarray
    affordance: dict | None = None
    doorway: Doorway | None = None
    place: "Place | None" = None


@dataclass
class SceneGrid:
    """Everything baked from a scene's geometry.

    Attributes
    ----------
    walkable : WalkableGrid
    sdf : SdfGrid
    objects : list of ObjectInfo
    bake_seconds : dict
        Wall time of each bake, ``{"sdf": s, "walkable": s}``.
    regions : (nx, ny) int16 or None
        Each walkable-grid cell's room index, -1 off the floor (:func:`pipeline.scene.rooms.split_floor`).
    places : list of ObjectInfo
        The rooms' places (``ObjectInfo.place`` set), not among ``objects``.
    """

    walkable: WalkableGrid
    sdf: SdfGrid
    objects: list[ObjectInfo]
    bake_seconds: dict = field(default_factory=dict)
    regions: np.ndarray | None = None
    places: list[ObjectInfo] = field(default_factory=list)

    def object(self, name: str) -> ObjectInfo:
        """Return the object called ``name``; SceneError naming the known ones if none."""
        for info in self.objects:
            if info.name == name:
                return info
        raise SceneError(f"no object named {name!r}; known objects: "
                         f"{', '.join(sorted(o.name for o in self.objects))}", where=name)


def mesh_bounds(meshes: Sequence[Mesh]) -> np.ndarray:
    """Return the box around all vertices of ``meshes``, (2, 3) float64 metres."""
    points = np.concatenate([np.asarray(v, dtype=np.float64).reshape(-1, 3) for v, _ in meshes])
    return np.stack([points.min(axis=0), points.max(axis=0)])


def bake_scene_grid(objects: Sequence[tuple[str, str, str, Sequence[Mesh]]], bounds: np.ndarray,
                    floor_labels: frozenset[str] | set[str] = frozenset({"floor"}),
                    cell: float = 0.05, agent_radius: float = 0.15,
                    doorways: dict[str, Doorway] | None = None, scene_name: str = "") -> SceneGrid:
    """Return the scene's SDF, walkable grid and object table.

    Floor objects feed the floor raster only (the floor is solid below z = 0 through
    the SDF's floor slab); floor coverings (rugs: ``FLOOR_COVER_CLASSES``) are walked on and
    feed neither; every other object (walls, ceiling, furniture) is solid.
    Objects labelled as in ``SHELL_LABELS`` are baked as shells (``bake_sdf(shell=...)``).
    Every door gets its doorway (given, or :func:`pipeline.scene.doors.infer_doorway`), and
    doorways to the outside are taken out of the walkable grid
    (:func:`pipeline.scene.doors.clear_thresholds`). The floor is split into rooms and their places
    (:func:`pipeline.scene.rooms.scene_places`, :func:`place_rows`).

    Parameters
    ----------
    objects : sequence of (name, label, prim_path, meshes)
        ``meshes`` is a list of world-space ``((v, 3) float, (f, 3) int)``, metres.
    bounds : (2, 3) float
        SDF grid box, metres; include room below z = 0 for the floor slab.
    floor_labels : set of str
        Labels of walkable floor objects.
    cell : float
        Cell size of both grids, metres.
    agent_radius : float
        Walkable erosion radius, metres.
    doorways : dict of str to Doorway, optional
        Known doorways by object name (the presets'); other doors' are inferred.
    scene_name : str
        The preset's or file's name (a one-room scene answers to it when it names a room).

    Returns
    -------
    SceneGrid
    """
    floor_meshes, obstacle_meshes, shell, infos = [], [], [], []
    bounds = np.asarray(bounds, dtype=np.float64)
    for name, label, prim_path, meshes in objects:
        meshes = [m for m in meshes if len(np.asarray(m[1]).reshape(-1, 3))]
        if not meshes:
            raise SceneError(f"object {name!r} has no triangles; give it a mesh or remove it",
                             where=prim_path)
        infos.append(ObjectInfo(name=name, label=label, prim_path=prim_path, bounds=mesh_bounds(meshes)))
        # What lies far outside the grids (a ground plane round the building) is never sampled.
        meshes = [crop_to_box(v, f, bounds[0] - cell, bounds[1] + cell, CROP_EDGE_M) for v, f in meshes]
        meshes = [m for m in meshes if len(m[1])]
        if not meshes:
            continue
        if label in floor_labels:
            floor_meshes.extend(meshes)
            continue
        if canonical_class(label) in FLOOR_COVER_CLASSES:
            continue
        vertices = np.concatenate([np.asarray(v, dtype=np.float64).reshape(-1, 3) for v, _ in meshes])
        offsets = np.cumsum([0] + [len(np.asarray(v).reshape(-1, 3)) for v, _ in meshes[:-1]])
        faces = np.concatenate([np.asarray(f, dtype=np.int64).reshape(-1, 3) + o
                                for (_, f), o in zip(meshes, offsets)])
        obstacle_meshes.append((vertices, faces))
        shell.append(label in SHELL_LABELS)
    if not floor_meshes:
        raise SceneError(f"no object is labelled as floor ({', '.join(sorted(floor_labels))}); "
                         f"label the floor object or pass its label in floor_labels")
    started = time.perf_counter()
    sdf = bake_sdf(obstacle_meshes, bounds, cell=cell, floor_solid=True, shell=shell)
    baked_sdf = time.perf_counter()
    walkable = bake_walkable(floor_meshes, sdf, cell=cell, agent_radius=agent_radius)
    floor = floor_raster(floor_meshes, cell)
    for info in infos:
        if is_door(info.label):
            given = (doorways or {}).get(info.name)
            info.doorway = (replace(given, prim_path=info.prim_path) if given is not None
                            else infer_doorway(info.prim_path, info.bounds, sdf, walkable, floor))
    clear_thresholds(walkable, [info.doorway for info in infos if info.doorway is not None])
    regions, places = scene_places(walkable, infos, scene_name)
    done = time.perf_counter()
    return SceneGrid(walkable=walkable, sdf=sdf, objects=infos, regions=regions,
                     places=place_rows(regions, walkable, places),
                     bake_seconds={"sdf": baked_sdf - started, "walkable": done - baked_sdf})


def place_rows(regions: np.ndarray, walkable: WalkableGrid, places: Sequence[Place]) -> list[ObjectInfo]:
    """Return each place as an object-table row a walk can target: name and ``place`` its own, label
    its room word, prim ``<ROOMS_PATH>/<name>``, bounds its room's box (``rooms.place_bounds``).

    ``regions`` : (nx, ny) int16, the room index of each cell of ``walkable``.
    """
    return [ObjectInfo(place.name, place.word, f"{ROOMS_PATH}/{place.name}",
                       place_bounds(regions, walkable, place.index), place=place) for place in places]


def room_grid_bounds(room_bounds: np.ndarray) -> np.ndarray:
    """Return the SDF box of a room, (2, 3) metres: its interior grown by ``GRID_MARGIN_M``, at
    least ``MIN_GRID_TOP_M`` tall."""
    bounds = np.asarray(room_bounds, dtype=float) + GRID_MARGIN_M
    bounds[1, 2] = max(bounds[1, 2], MIN_GRID_TOP_M)
    return bounds


def bake_room(room, prim_root: str = "/Shot/Scene") -> SceneGrid:
    """Return the SceneGrid of a Room as the scene module bakes it and ``load_scene_grid`` reads it.

    Parameters
    ----------
    room : pipeline.scene.room.Room
    prim_root : str
        Parent prim of the objects (their ``prim_path`` is ``<prim_root>/<name>``).
    """
    grid = bake_scene_grid([(o.name, o.label, f"{prim_root}/{o.name}", o.world_meshes()) for o in room.objects],
                           bounds=room_grid_bounds(room.bounds),
                           doorways={o.name: o.doorway for o in room.objects if o.doorway is not None},
                           scene_name=room.name)
    for obj in room.objects:
        if obj.affordance is not None:
            grid.object(obj.name).affordance = {
                "kinds": list(obj.affordance.kinds), "seat_height_m": float(obj.affordance.seat_height_m),
                "surface": np.asarray(obj.affordance.surface, float),
                "facing": np.asarray(obj.affordance.facing, float)}
    return grid
