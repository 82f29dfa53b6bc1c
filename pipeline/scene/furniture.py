"""Furniture from Debian's CC0 Sweet Home 3D library, normalised as Sweet Home 3D does.

The library is a zip (``.sh3f``): ``PluginFurnitureCatalog.properties`` lists each item's
model (OBJ + MTL + textures), size in cm and seat height (``dropOnTopElevation``). OBJ models
are in cm, +Y up, front +Z, with arbitrary origins. Normalising: apply ``modelRotation``,
centre x/z, bottom at 0, scale to the catalog width/depth/height, then turn Y-up into our
Z-up so the front faces -Y, in metres.
"""
import re
import zipfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import PurePosixPath
from pathlib import Path

import numpy as np

from pipeline.errors import SceneError
from pipeline.scene.room import Material, MeshPart

LIBRARY_PATH = Path("/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f")
LIBRARY_LICENSE = "CC0-1.0 (Blend Swap CC-0, Sweet Home 3D furniture library)"
# These two ship CC-BY 3.0 files inside the otherwise CC0 library.
EXCLUDED_IDS = frozenset({"winchesterArmchair", "winchesterSofa"})
# Sweet Home 3D (x right, y up, z front) -> ours (x right, z up, -y front).
_Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class CatalogItem:
    """One catalog entry.

    Parameters
    ----------
    item_id : str
        Short id, e.g. ``"couch"`` (the part after ``#`` in the catalog's ``id``).
    name : str
    model : str
        Path of the OBJ inside the zip.
    size_m : (3,) tuple of float
        Width (x), depth (y), height (z) in metres.
    seat_height_m : float or None
        ``dropOnTopElevation`` in metres, where the catalog gives a positive one.
    model_rotation : (3, 3) tuple or None
        Row-major rotation applied to the OBJ before normalising.
    creator : str
    """

    item_id: str
    name: str
    model: str
    size_m: tuple[float, float, float]
    seat_height_m: float | None
    model_rotation: tuple[tuple[float, ...], ...] | None
    creator: str


def library_available(library: Path = LIBRARY_PATH) -> bool:
    """Return True when the Sweet Home 3D CC0 library file exists."""
    return library.is_file()


@lru_cache(maxsize=4)
def read_catalog(library: Path = LIBRARY_PATH) -> dict[str, CatalogItem]:
    """Return the library's items by short id, CC-BY items excluded.

    Raises
    ------
    SceneError
        The library is missing or is not a Sweet Home 3D furniture zip.
    """
    if not library.is_file():
        raise SceneError("the Sweet Home 3D CC0 furniture library is missing; install it with "
                         "'apt-get install sweethome3d-furniture'", where=str(library))
    try:
        with zipfile.ZipFile(library) as archive:
            text = archive.read("PluginFurnitureCatalog.properties").decode("latin-1")
    except (zipfile.BadZipFile, KeyError) as error:
        raise SceneError(f"expected a .sh3f zip with PluginFurnitureCatalog.properties ({error}); "
                         "reinstall sweethome3d-furniture", where=str(library)) from None
    entries: dict[int, dict[str, str]] = {}
    for line in text.splitlines():
        key, sep, value = line.strip().partition("=")
        match = re.fullmatch(r"(\w+)#(\d+)", key)
        if sep and match and not line.lstrip().startswith("#"):
            entries.setdefault(int(match.group(2)), {})[match.group(1)] = value.strip()
    items = {}
    for entry in entries.values():
        item_id = entry["id"].split("#")[-1]
        if item_id in EXCLUDED_IDS or "model" not in entry:
            continue
        rotation = None
        if "modelRotation" in entry:
            values = [float(v) for v in entry["modelRotation"].split()]
            rotation = tuple(tuple(values[row * 3:row * 3 + 3]) for row in range(3))
        seat_cm = float(entry.get("dropOnTopElevation", "-1"))
        items[item_id] = CatalogItem(
            item_id=item_id, name=entry.get("name", item_id), model=entry["model"].lstrip("/"),
            size_m=tuple(float(entry[k]) / 100.0 for k in ("width", "depth", "height")),
            seat_height_m=seat_cm / 100.0 if seat_cm > 0 else None,
            model_rotation=rotation, creator=entry.get("creator", ""))
    return items


def catalog_item(item_id: str, library: Path = LIBRARY_PATH) -> CatalogItem:
    """Return the catalog entry ``item_id`` (SceneError listing close ids if absent)."""
    items = read_catalog(library)
    if item_id not in items:
        close = sorted(i for i in items if i.lower()[:4] == item_id.lower()[:4])
        raise SceneError(f"no furniture item {item_id!r} in the CC0 library; expected one of its "
                         f"ids (similar: {', '.join(close) or 'none'})", where=str(library))
    return items[item_id]


def parse_mtl(text: str, read_texture, prefix: str) -> dict[str, Material]:
    """Return the MTL's materials by name: Kd, d/Tr, Ns -> roughness, map_Kd bytes.

    ``read_texture(file_name) -> bytes | None`` fetches a map_Kd file next to the MTL (only
    the file name is used: some MTLs name absolute Windows paths).
    """
    materials: dict[str, dict] = {}
    current = None
    for raw in text.splitlines():
        words = raw.strip().split(maxsplit=1)
        if not words or words[0].startswith("#"):
            continue
        key, rest = words[0], (words[1].strip() if len(words) > 1 else "")
        if key == "newmtl":
            current = materials.setdefault(rest, {"Kd": (0.8, 0.8, 0.8), "d": 1.0, "Ns": 10.0})
        elif current is None:
            continue
        elif key == "Kd":
            current["Kd"] = tuple(float(v) for v in rest.split()[:3])
        elif key == "d":
            current["d"] = float(rest.split()[0])
        elif key == "Tr":
            current["d"] = 1.0 - float(rest.split()[0])
        elif key == "Ns":
            current["Ns"] = float(rest.split()[0])
        elif key == "map_Kd":
            current["map_Kd"] = rest.split()[-1] if rest else None
    result = {}
    for name, values in materials.items():
        texture = texture_name = None
        if values.get("map_Kd"):
            texture_name = PurePosixPath(values["map_Kd"].replace("\\", "/")).name
            texture = read_texture(texture_name)
            texture_name = texture_name if texture is not None else None
        # Blinn-Phong exponent -> roughness: the usual sqrt(2 / (Ns + 2)) mapping.
        roughness = float(np.clip(np.sqrt(2.0 / (values["Ns"] + 2.0)), 0.05, 1.0))
        result[name] = Material(name=_safe_name(f"{prefix}_{name}"),
                                diffuse_rgb=np.clip(np.array(values["Kd"], dtype=np.float64), 0, 1),
                                roughness=roughness, opacity=float(np.clip(values["d"], 0, 1)),
                                texture=texture, texture_name=texture_name)
    return result


def _safe_name(text: str) -> str:
    """Return ``text`` as a valid USD prim name (letters, digits, underscores)."""
    name = re.sub(r"\W", "_", text)
    return name if name and not name[0].isdigit() else f"_{name}"


def parse_obj(text: str) -> tuple[np.ndarray, np.ndarray, list[tuple[str, str, np.ndarray]], str | None]:
    """Return OBJ positions (n, 3), texcoords (t, 2), corner arrays per (object, material), mtllib.

    Each group is ``(object name, material name, corners)``; corners are ``(m, 3, 2)``
    int64: (position, texcoord) 0-based per triangle corner, texcoord -1 where absent.
    Objects are named by ``o`` (or ``g``) lines. Polygons are fan-triangulated.
    """
    positions, texcoords = [], []
    corners_by_group: dict[tuple[str, str], list] = {}
    object_name, material_name = "default", "default"
    current: list = corners_by_group.setdefault((object_name, material_name), [])
    mtllib = None
    for line in text.splitlines():
        if line.startswith("v "):
            positions.append(line.split()[1:4])
        elif line.startswith("vt "):
            texcoords.append(line.split()[1:3])
        elif line.startswith("f "):
            polygon = []
            for corner in line.split()[1:]:
                fields = corner.split("/")
                vertex = int(fields[0])
                vertex = vertex - 1 if vertex > 0 else len(positions) + vertex
                texture = -1
                if len(fields) > 1 and fields[1]:
                    texture = int(fields[1])
                    texture = texture - 1 if texture > 0 else len(texcoords) + texture
                polygon.append((vertex, texture))
            for k in range(1, len(polygon) - 1):
                current.append((polygon[0], polygon[k], polygon[k + 1]))
        elif line.startswith(("usemtl", "o ", "g ")):
            value = line.split(maxsplit=1)[1].strip() if len(line.split()) > 1 else "default"
            if line.startswith("usemtl"):
                material_name = value
            else:
                object_name = value
            current = corners_by_group.setdefault((object_name, material_name), [])
        elif line.startswith("mtllib"):
            mtllib = line.split(maxsplit=1)[1].strip()
    position_array = np.array(positions, dtype=np.float64).reshape(-1, 3)
    texcoord_array = np.array([t + ["0"] * (2 - len(t)) for t in texcoords],
                              dtype=np.float64).reshape(-1, 2)
    groups = [(obj, material, np.array(corners, dtype=np.int64).reshape(-1, 3, 2))
              for (obj, material), corners in corners_by_group.items() if corners]
    return position_array, texcoord_array, groups, mtllib


@lru_cache(maxsize=64)
def _unit_model(item_id: str, library: Path) -> tuple[MeshPart, ...]:
    """Return the item's parts normalised to a unit box: x, y in [-0.5, 0.5], z in [0, 1].

    Z-up, front -Y. Arrays are read-only because the cache shares them.
    """
    item = catalog_item(item_id, library)
    folder = PurePosixPath(item.model).parent
    with zipfile.ZipFile(library) as archive:
        positions, texcoords, by_object, mtllib = parse_obj(
            archive.read(item.model).decode("utf-8", errors="replace"))
        members = set(archive.namelist())

        def read_texture(file_name: str) -> bytes | None:
            member = str(folder / file_name)
            return archive.read(member) if member in members else None

        materials = {}
        if mtllib and str(folder / mtllib) in members:
            materials = parse_mtl(archive.read(str(folder / mtllib)).decode("utf-8", "replace"),
                                  read_texture, item_id)
    # A catalog model is one object: merge its OBJ groups by material.
    merged: dict[str, list] = {}
    for _, material_name, corners in by_object:
        merged.setdefault(material_name, []).append(corners)
    groups = [(name, np.concatenate(chunks)) for name, chunks in merged.items()]
    if not groups:
        raise SceneError(f"model {item.model} has no faces; expected an OBJ with faces "
                         "(reinstall sweethome3d-furniture)", where=str(library))
    if item.model_rotation is not None:
        positions = positions @ np.array(item.model_rotation).T
    used = np.unique(np.concatenate([corners[..., 0].ravel() for _, _, corners in by_object]))
    low, high = positions[used].min(axis=0), positions[used].max(axis=0)
    centre = np.array([(low[0] + high[0]) / 2, low[1], (low[2] + high[2]) / 2])
    unit = (positions - centre) / np.maximum(high - low, 1e-9)
    unit = unit @ _Y_UP_TO_Z_UP.T
    # This library's v runs downwards relative to USD's st (stack notes, Assets): flip it.
    parts = tuple(mesh_part(unit, texcoords, corners, materials.get(name) or Material(
        name=_safe_name(f"{item_id}_{name}"), diffuse_rgb=np.full(3, 0.7)), flip_v=True)
        for name, corners in groups)
    for part in parts:
        for array in (part.vertices, part.faces, part.uvs):
            if array is not None:
                array.setflags(write=False)
    return parts


def mesh_part(positions: np.ndarray, texcoords: np.ndarray, corners: np.ndarray,
              material: Material, flip_v: bool) -> MeshPart:
    """Return one MeshPart from OBJ arrays (see :func:`parse_obj`), one vertex per (v, vt) pair.

    ``positions`` (n, 3) are used as given (metres). UVs are kept when every corner has one;
    ``flip_v`` maps v to 1 - v.
    """
    has_uv = bool(len(texcoords)) and bool(np.all(corners[..., 1] >= 0))
    keys = corners.reshape(-1, 2) if has_uv else corners[..., 0].reshape(-1, 1)
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    uvs = None
    if has_uv:
        uvs = texcoords[unique[:, 1]].astype(np.float32)
        if flip_v:
            uvs[:, 1] = 1.0 - uvs[:, 1]
    return MeshPart(vertices=positions[unique[:, 0]].astype(np.float32),
                    faces=inverse.reshape(-1, 3).astype(np.int32), uvs=uvs, material=material)


def load_item(item_id: str, size_m: tuple[float, float, float] | None = None,
              library: Path = LIBRARY_PATH) -> list[MeshPart]:
    """Return the item's mesh parts, normalised, in metres, object-local.

    Parameters
    ----------
    item_id : str
        Catalog short id, e.g. ``"couch"``.
    size_m : (3,) float, optional
        Width (x), depth (y), height (z) in metres; default the catalog size. Any size
        resizes the item (e.g. a dining table used as a 1.0 x 0.6 x 0.45 m coffee table).
    library : Path

    Returns
    -------
    list of MeshPart
        Footprint centred on the origin, bottom at z = 0, front facing -Y.
    """
    item = catalog_item(item_id, library)
    scale = np.asarray(size_m if size_m is not None else item.size_m, dtype=np.float32)
    return [MeshPart(vertices=part.vertices * scale, faces=part.faces, uvs=part.uvs,
                     material=part.material) for part in _unit_model(item_id, library)]
