"""Import a scene file (glTF/GLB, OBJ, PLY, USD) as a Room of labelled objects.

Objects come out in world coordinates (identity transforms), Z-up, metres, shifted so the
top of the object labelled ``floor`` is at z = 0. Labels come from UsdSemantics (taxonomy
``class``), else from object names (``Sofa_01`` -> ``sofa``, ``CoffeeTable.002`` ->
``coffee_table``), and a label map overrides both.
"""
import io
import re
from pathlib import Path

import numpy as np

from pipeline.errors import SceneError
from pipeline.scene.affordance import estimate_affordance, surroundings
from pipeline.scene.furniture import mesh_part, parse_mtl, parse_obj
from pipeline.scene.room import Material, MeshPart, Room, SceneObject
from pipeline.scene.vocabulary import label_key

TRIMESH_SUFFIXES = frozenset({".glb", ".gltf", ".obj", ".ply"})
USD_SUFFIXES = frozenset({".usd", ".usda", ".usdc", ".usdz"})
# glTF is Y-up by specification and most OBJ exporters write Y-up: (x, y, z) -> (x, -z, y).
_Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
_GREY = np.array([0.6, 0.6, 0.6])
#: A file without unit metadata whose scene is taller than this many units is in centimetres
#: (and taller than 100 times that, millimetres): no room is 20 m high.
CENTIMETRE_HEIGHT_UNITS = 20.0


def label_from_name(name: str) -> str:
    """Return the lowercase class token of an object name (:func:`pipeline.scene.vocabulary.label_key`).

    ``"Sofa_01"`` -> ``"sofa"``, ``"CoffeeTable.002"`` -> ``"coffee_table"``, ``"TV"`` -> ``"tv"``.
    """
    return label_key(name)


def _prim_name(name: str, taken: set[str]) -> str:
    """Return ``name`` made a valid, unused USD prim name (adds it to ``taken``)."""
    base = re.sub(r"\W", "_", name) or "Object"
    if base[0].isdigit():
        base = f"_{base}"
    candidate, number = base, 1
    while candidate in taken:
        candidate = f"{base}_{number:02d}"
        number += 1
    taken.add(candidate)
    return candidate


def _srgb_to_linear(rgb: np.ndarray) -> np.ndarray:
    """Return linear values of sRGB-encoded ``rgb`` (..., 3) in 0..1."""
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def _png_bytes(image) -> bytes:
    """Return a PIL image encoded as PNG file bytes."""
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def _trimesh_part(mesh, rotation: np.ndarray, transform: np.ndarray, name: str) -> MeshPart:
    """Return a trimesh mesh as a world-space MeshPart: node ``transform`` (4, 4), then ``rotation``."""
    vertices = np.asarray(mesh.vertices, np.float64) @ transform[:3, :3].T + transform[:3, 3]
    vertices = vertices @ rotation.T
    visual = mesh.visual
    material = visual.material if getattr(visual, "kind", None) == "texture" else None
    color = np.asarray(getattr(material if material is not None else visual, "main_color",
                               [153, 153, 153, 255]), np.float64) / 255.0
    texture = None
    image = getattr(material, "image", None) if material is not None else None
    if image is None and material is not None:
        image = getattr(material, "baseColorTexture", None)
    uvs = None
    if image is not None and getattr(visual, "uv", None) is not None and len(visual.uv) == len(vertices):
        texture = _png_bytes(image)
        uvs = np.asarray(visual.uv, np.float32)
    return MeshPart(vertices=vertices.astype(np.float32), faces=np.asarray(mesh.faces, np.int32),
                    uvs=uvs, material=Material(
                        name=re.sub(r"\W", "_", f"{name}_material"),
                        diffuse_rgb=_srgb_to_linear(np.clip(color[:3], 0, 1)),
                        opacity=float(np.clip(color[3], 0, 1)) if len(color) > 3 else 1.0,
                        texture=texture, texture_name=f"{name}.png" if texture else None))


def _load_trimesh(path: Path) -> list[tuple[str, str | None, list[MeshPart]]]:
    """Return ``(object name, file label or None, parts)`` for a glTF/GLB/PLY file.

    Each top-level node (with all the geometry below it) is one object.
    """
    import trimesh

    try:
        scene = trimesh.load(str(path), force="scene", process=False)
    except Exception as error:  # trimesh raises many unrelated types for garbage input
        raise SceneError(f"cannot read it as a {path.suffix} scene ({type(error).__name__}: "
                         f"{error}); expected a mesh file exported from a DCC tool",
                         where=str(path)) from None
    rotation = np.eye(3) if path.suffix.lower() == ".ply" else _Y_UP_TO_Z_UP
    parents = scene.graph.transforms.parents
    groups: dict[str, list[MeshPart]] = {}
    for node in sorted(scene.graph.nodes_geometry):
        transform, geometry_name = scene.graph[node]
        mesh = scene.geometry.get(geometry_name)
        if mesh is None or not hasattr(mesh, "faces") or len(mesh.faces) == 0:
            continue
        top = node
        while parents.get(top) not in (None, scene.graph.base_frame):
            top = parents[top]
        groups.setdefault(top, []).append(_trimesh_part(mesh, rotation, np.asarray(transform), node))
    return [(name, None, parts) for name, parts in groups.items()]


def _input_value(inputs: dict, name: str, default: float) -> float:
    """Return the float value of shader input ``name``, or ``default`` when unset."""
    value = inputs[name].Get() if name in inputs else None
    return default if value is None else float(value)


def _usd_part(mesh_prim, to_world: np.ndarray, name: str) -> MeshPart | None:
    """Return a USD Mesh as a triangulated world-space MeshPart, or None when it is empty."""
    from pxr import UsdGeom, UsdShade

    mesh = UsdGeom.Mesh(mesh_prim)
    points = mesh.GetPointsAttr().Get()
    counts = mesh.GetFaceVertexCountsAttr().Get()
    indices = mesh.GetFaceVertexIndicesAttr().Get()
    if not points or not counts or not indices:
        return None
    points = np.asarray(points, np.float64)
    counts = np.asarray(counts, np.int64)
    indices = np.asarray(indices, np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    # Fan triangulation: polygon corners (0, k + 1, k + 2) for k in 0..count-3.
    triangles_per_polygon = np.maximum(counts - 2, 0)
    polygon = np.repeat(np.arange(len(counts)), triangles_per_polygon)
    first_triangle = np.cumsum(triangles_per_polygon) - triangles_per_polygon
    k = np.arange(len(polygon)) - first_triangle[polygon]
    start = starts[polygon]
    corners = np.stack([start, start + k + 1, start + k + 2], axis=1)
    homogeneous = np.column_stack([points, np.ones(len(points))])
    world = (homogeneous @ to_world)[:, :3]
    vertices, faces, uvs = world, indices[corners], None
    primvar = UsdGeom.PrimvarsAPI(mesh).GetPrimvar("st")
    st = primvar.Get() if primvar and primvar.HasValue() else None
    texture = texture_name = None
    diffuse, opacity, roughness = _GREY, 1.0, 0.6
    bound, _ = UsdShade.MaterialBindingAPI(mesh_prim).ComputeBoundMaterial()
    if bound:
        shader = bound.ComputeSurfaceSource()[0]
        if shader:
            inputs = {i.GetBaseName(): i for i in shader.GetInputs()}
            if "diffuseColor" in inputs:
                value = inputs["diffuseColor"].Get()
                if value is not None:
                    diffuse = np.asarray(value, np.float64)
                source = inputs["diffuseColor"].GetConnectedSources()[0]
                if source:
                    file_input = source[0].source.GetInput("file")
                    asset = file_input.Get() if file_input else None
                    if asset is not None and asset.resolvedPath and Path(asset.resolvedPath).is_file():
                        texture = Path(asset.resolvedPath).read_bytes()
                        texture_name = Path(asset.resolvedPath).name
            opacity = _input_value(inputs, "opacity", 1.0)
            roughness = _input_value(inputs, "roughness", 0.6)
    if st is not None and texture is not None:
        st = np.asarray(st, np.float32)
        interpolation = primvar.GetInterpolation()
        if interpolation == UsdGeom.Tokens.vertex and len(st) == len(points):
            uvs = st
        elif interpolation == UsdGeom.Tokens.faceVarying and len(st) == len(indices):
            # One vertex per face corner so each corner keeps its own st.
            vertices, uvs = world[indices[corners].ravel()], st[corners.ravel()]
            faces = np.arange(len(corners) * 3).reshape(-1, 3)
    if uvs is None:
        texture = texture_name = None
    return MeshPart(vertices=vertices.astype(np.float32), faces=faces.astype(np.int32), uvs=uvs,
                    material=Material(name=re.sub(r"\W", "_", f"{name}_material"),
                                      diffuse_rgb=np.clip(diffuse, 0, 1), roughness=roughness,
                                      opacity=opacity, texture=texture, texture_name=texture_name))


def _load_obj(path: Path) -> list[tuple[str, str | None, list[MeshPart]]]:
    """Return ``(object name, None, parts)`` per ``o``/``g`` object of an OBJ file, Y-up -> Z-up.

    Parsed here rather than by trimesh, which merges objects that have no material.
    """
    positions, texcoords, groups, mtllib = parse_obj(path.read_text(errors="replace"))

    def read_texture(file_name: str) -> bytes | None:
        candidate = path.parent / file_name
        return candidate.read_bytes() if candidate.is_file() else None

    materials = {}
    if mtllib and (path.parent / mtllib).is_file():
        materials = parse_mtl((path.parent / mtllib).read_text(errors="replace"), read_texture, path.stem)
    world = positions @ _Y_UP_TO_Z_UP.T
    objects: dict[str, list[MeshPart]] = {}
    for object_name, material_name, corners in groups:
        material = materials.get(material_name) or Material(
            name=re.sub(r"\W", "_", f"{object_name}_material"), diffuse_rgb=_GREY)
        objects.setdefault(object_name, []).append(
            mesh_part(world, texcoords, corners, material, flip_v=False))
    return [(name, None, parts) for name, parts in objects.items()]


def _load_usd(path: Path) -> tuple[list[tuple[str, str | None, list[MeshPart]]], np.ndarray]:
    """Return ``(object name, class label or None, parts)`` for each mesh-holding child of
    the default prim (meshes in world space, converted to Z-up metres) and the row-vector
    matrix (4, 4) from the default prim's parent space to that world (before the floor shift)."""
    from pxr import Usd, UsdGeom, UsdSemantics

    try:
        stage = Usd.Stage.Open(str(path))
    except Exception as error:  # pxr raises Tf.ErrorException for unreadable layers
        raise SceneError(f"cannot open it as USD ({str(error).strip().splitlines()[-1]}); "
                         "expected a .usd/.usda/.usdc/.usdz scene", where=str(path)) from None
    root = stage.GetDefaultPrim() or next(iter(stage.GetPseudoRoot().GetChildren()), None)
    if root is None:
        raise SceneError("the stage has no prims; expected a default prim holding the scene's "
                         "objects", where=str(path))
    scale = UsdGeom.GetStageMetersPerUnit(stage)
    convert = np.eye(4)
    convert[:3, :3] = scale * (_Y_UP_TO_Z_UP.T if UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
                               else np.eye(3))
    cache = UsdGeom.XformCache()
    objects = []
    for child in root.GetChildren():
        parts = []
        for prim in Usd.PrimRange(child):
            if prim.IsA(UsdGeom.Mesh):
                # USD matrices are row-vector: p_world = p @ M; then Y-up -> Z-up and scale.
                to_world = np.asarray(cache.GetLocalToWorldTransform(prim), np.float64) @ convert
                part = _usd_part(prim, to_world, f"{child.GetName()}_{prim.GetName()}")
                if part is not None:
                    parts.append(part)
        if not parts:
            continue
        label = None
        if child.HasAPI(UsdSemantics.LabelsAPI, "class"):
            labels = UsdSemantics.LabelsAPI(child, "class").GetLabelsAttr().Get()
            label = str(labels[0]).lower() if labels else None
        objects.append((child.GetName(), label, parts))
    return objects, np.asarray(cache.GetLocalToWorldTransform(root), np.float64) @ convert


def _fix_axes_and_units(objects: list[SceneObject], floors: list[SceneObject]) -> list[str]:
    """Turn a file read with the default up axis but written Z-up, and scale centimetres or
    millimetres to metres, in place; return the notes saying what was done.

    Formats without axis or unit metadata (OBJ, PLY, and glTF files that break the spec)
    are judged by their floor: the axis it is thinnest along is up. A scene taller than
    ``CENTIMETRE_HEIGHT_UNITS`` is in centimetres (over 100 times that, millimetres).
    """
    notes = []
    floor_points = np.concatenate([part.vertices for obj in floors for part in obj.parts])
    extent = np.ptp(floor_points, axis=0)
    if extent[1] < 0.2 * min(extent[0], extent[2]) and extent[2] > extent[1]:
        # Read as Y-up, (x, y, z) -> (x, -z, y); the file was Z-up: undo it.
        for obj in objects:
            for part in obj.parts:
                part.vertices = (part.vertices.astype(np.float64) @ _Y_UP_TO_Z_UP).astype(np.float32)
        notes.append("the floor lies flat in the file's x-y plane: read the file as Z-up")
    points = np.concatenate([part.vertices for obj in objects for part in obj.parts])
    height = float(np.ptp(points[:, 2]))
    if height > CENTIMETRE_HEIGHT_UNITS:
        scale, unit = (0.001, "millimetres") if height > 100 * CENTIMETRE_HEIGHT_UNITS else (0.01, "centimetres")
        for obj in objects:
            for part in obj.parts:
                part.vertices = part.vertices * np.float32(scale)
        notes.append(f"the scene is {height:.0f} units tall: read its units as {unit}")
    return notes


def load_scene_file(path: Path, label_map: dict[str, str] | None = None) -> Room:
    """Return the scene in ``path`` as a Room of labelled world-space objects.

    Parameters
    ----------
    path : Path
        ``.glb``/``.gltf``/``.obj``/``.ply`` (via trimesh; glTF and OBJ are read as Y-up,
        PLY as Z-up) or ``.usd``/``.usda``/``.usdc``/``.usdz`` (each child prim of the
        default prim that holds meshes is one object; stage upAxis and metersPerUnit honoured).
    label_map : dict of str to str, optional
        Object name -> label, overriding labels from the file and from names.

    Returns
    -------
    Room
        Identity-transform objects, the floor top at z = 0 (the shift is in ``notes``),
        affordances estimated for seats and beds, no lights.

    Raises
    ------
    SceneError
        The file is missing or not a scene, a label-map name matches no object, or no
        object is labelled ``floor``.
    """
    path = Path(path)
    if not path.is_file():
        raise SceneError("scene file not found; expected an existing .glb/.gltf/.obj/.ply/.usd* "
                         "file or a preset name", where=str(path))
    suffix = path.suffix.lower()
    source_to_world = None
    if suffix in USD_SUFFIXES:
        loaded, source_to_world = _load_usd(path)
    elif suffix == ".obj":
        loaded = _load_obj(path)
    elif suffix in TRIMESH_SUFFIXES:
        loaded = _load_trimesh(path)
    else:
        raise SceneError(f"unsupported scene format {suffix or '(no extension)'!r}; expected one of "
                         f"{', '.join(sorted(TRIMESH_SUFFIXES | USD_SUFFIXES))}", where=str(path))
    if not loaded:
        raise SceneError("no meshes with faces found; expected a scene of mesh objects",
                         where=str(path))
    label_map = dict(label_map or {})
    taken: set[str] = set()
    objects = []
    for original, file_label, parts in loaded:
        name = _prim_name(original, taken)
        label = label_key(label_map.get(original, label_map.get(name, file_label or original)))
        objects.append(SceneObject(name, label, parts, np.eye(4), None, path.name, "as in the source file"))
    known = {original for original, _, _ in loaded} | {obj.name for obj in objects}
    missing = sorted(set(label_map) - known)
    if missing:
        raise SceneError(f"label map names objects that are not in the scene: {', '.join(missing)}; "
                         f"expected names among {', '.join(sorted(o.name for o in objects))}",
                         where=str(path))
    floors = [obj for obj in objects if obj.label == "floor"]
    if not floors:
        raise SceneError("no floor: no object is labelled 'floor'; label a prim 'floor' or pass "
                         "--labels NAME=floor", where=str(path))
    notes = [] if suffix in USD_SUFFIXES else _fix_axes_and_units(objects, floors)
    floor_top = max(float(part.vertices[:, 2].max()) for obj in floors for part in obj.parts)
    if source_to_world is not None:
        source_to_world = source_to_world.copy()
        source_to_world[3, 2] -= floor_top
    if abs(floor_top) > 1e-6:
        for obj in objects:
            for part in obj.parts:
                part.vertices = part.vertices - np.array([0, 0, floor_top], np.float32)
        notes.append(f"floor top was at z = {floor_top:.4f} m: scene shifted by {-floor_top:+.4f} m "
                     "so the floor top is at z = 0")
    floor_points = np.concatenate([p.vertices for obj in floors for p in obj.parts])
    top = max(float(p.vertices[:, 2].max()) for obj in objects for p in obj.parts)
    bounds = np.array([[*floor_points[:, :2].min(axis=0), 0.0], [*floor_points[:, :2].max(axis=0), top]])
    around = surroundings(objects, bounds)
    for obj in objects:
        obj.affordance = estimate_affordance(obj, around)
    return Room(name=_prim_name(path.stem, set()), objects=objects, lights=[], bounds=bounds, notes=notes,
                source_to_world=source_to_world)
