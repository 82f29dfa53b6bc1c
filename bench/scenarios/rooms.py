"""Real test meshes: boxes, an open box, a table with thin legs, a furnished room."""
import numpy as np
import trimesh

ROOM_SIZE = (6.0, 5.0, 2.7)
SDF_BOUNDS = np.array([[-0.2, -0.2, -0.2], [6.2, 5.2, 2.9]])


def box(low, high, subdivisions: int = 0) -> trimesh.Trimesh:
    """Return an axis-aligned box between two corners (metres), optionally subdivided."""
    low, high = np.asarray(low, float), np.asarray(high, float)
    mesh = trimesh.creation.box(extents=high - low)
    mesh.apply_translation((low + high) / 2)
    for _ in range(subdivisions):
        mesh = mesh.subdivide()
    return mesh


def open_box(low, high, subdivisions: int = 0) -> trimesh.Trimesh:
    """Return a box whose bottom faces (normal -z) are removed: not watertight."""
    mesh = box(low, high, subdivisions)
    keep = mesh.face_normals[:, 2] > -0.5
    return trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)


def holed_box(low, high) -> trimesh.Trimesh:
    """Return a subdivided box with a few faces removed from its top (a ~10 cm hole)."""
    mesh = box(low, high, subdivisions=3)
    centres = mesh.triangles_center
    top_centre = np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, high[2]])
    hole = np.linalg.norm(centres - top_centre, axis=1) < 0.06
    return trimesh.Trimesh(mesh.vertices, mesh.faces[~hole], process=False)


def table(x, y, width=1.2, depth=0.8, height=0.74, top=0.03, leg=0.03) -> trimesh.Trimesh:
    """Return a table: a thin top on 4 thin legs, one mesh, not watertight as a whole."""
    parts = [box([x, y, height - top], [x + width, y + depth, height])]
    for lx in (x + 0.05, x + width - 0.05 - leg):
        for ly in (y + 0.05, y + depth - 0.05 - leg):
            parts.append(box([lx, ly, 0.0], [lx + leg, ly + leg, height - top]))
    return trimesh.util.concatenate(parts)


def as_meshes(mesh: trimesh.Trimesh) -> list:
    """Return ``[(vertices, faces)]`` as the scene bakers take it."""
    return [(np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int64))]


def chair(x, y, seat=0.45, size=0.45, leg=0.03) -> trimesh.Trimesh:
    """Return a chair: a table-like seat with a backrest panel along +y."""
    back = box([x, y + size - 0.04, seat], [x + size, y + size, seat + 0.45])
    return trimesh.util.concatenate([table(x, y, size, size, seat, 0.04, leg), back])


def furnished_room(detail: int = 0) -> list:
    """Return a 6 x 5 x 2.7 m room for :func:`bake_scene_grid`: (name, label, prim_path, meshes).

    ``detail`` subdivides every furniture mesh that many times (detail 4: ~150k triangles).
    """
    sx, sy, sz = ROOM_SIZE
    wall = 0.1
    walls = trimesh.util.concatenate([
        box([0, 0, 0], [sx, wall, sz]), box([0, sy - wall, 0], [sx, sy, sz]),
        box([0, 0, 0], [wall, sy, sz]), box([sx - wall, 0, 0], [sx, sy, sz])])
    sofa = trimesh.util.concatenate([
        open_box([0.6, 3.8, 0.0], [2.8, 4.7, 0.45]), open_box([0.6, 4.45, 0.45], [2.8, 4.7, 0.9])])
    ball = trimesh.creation.icosphere(subdivisions=2, radius=0.3)
    ball.apply_translation([5.2, 0.8, 0.3])
    plant = trimesh.creation.cylinder(radius=0.2, height=1.0, sections=32)
    plant.apply_translation([5.4, 4.4, 0.5])
    furniture = [
        ("Sofa", "sofa", sofa),
        ("Table", "table", table(2.4, 1.6)),
        ("Chair_1", "chair", chair(2.6, 1.0)),
        ("Chair_2", "chair", chair(3.2, 1.0)),
        ("Cabinet", "cabinet", holed_box([4.6, 2.0, 0.0], [5.8, 2.5, 0.8])),
        ("Ball", "ball", ball),
        ("Plant", "plant", plant),
    ]
    objects = [("Floor", "floor", box([0, 0, -0.1], [sx, sy, 0.0])),
               ("Walls", "wall", walls),
               ("Ceiling", "ceiling", box([0, 0, sz], [sx, sy, sz + 0.1]))]
    objects += [(name, label, _subdivide(mesh, detail)) for name, label, mesh in furniture]
    return [(name, label, f"/Shot/Scene/{name}", as_meshes(mesh)) for name, label, mesh in objects]


def _subdivide(mesh: trimesh.Trimesh, times: int) -> trimesh.Trimesh:
    for _ in range(times):
        mesh = mesh.subdivide()
    return mesh
