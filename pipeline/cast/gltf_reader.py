"""Read a skinned character from glTF 2.0 (``.glb`` or ``.gltf`` with its buffers), numpy only.

What is read: the skin with the most joints (the rig) and every mesh node skinned to it or to
another skin over its joints (triangle primitives,
``POSITION``, ``JOINTS_n``/``WEIGHTS_n``), the joints' bind pose from the skin's
``inverseBindMatrices``, node scales (a centimetre rig under a 0.01-scaled armature reads in
metres) and each primitive material's ``baseColorFactor`` and ``roughnessFactor``. glTF is
Y-up; the result is Z-up. Textures are not read (a textured material keeps its colour factor).
"""
from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np

from pipeline.body.quaternion import quat_to_matrix
from pipeline.cast.rigged_asset import Y_UP_TO_Z_UP, AssetMaterial, RiggedAsset, sorted_asset
from pipeline.errors import CastError

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_TRIANGLES = 4


def _load(path: Path) -> tuple[dict, list[bytes]]:
    """Return the glTF JSON and its buffers' bytes."""
    where = str(path)
    data = path.read_bytes()
    chunk = None
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise CastError("the GLB is truncated", where)
        offset, chunks = 12, []
        while offset + 8 <= len(data):
            length, kind = struct.unpack_from("<I4s", data, offset)
            chunks.append((kind, data[offset + 8:offset + 8 + length]))
            offset += 8 + length
        document = json.loads(next((c for k, c in chunks if k == b"JSON"), b"{}"))
        chunk = next((c for k, c in chunks if k == b"BIN\x00"), None)
    else:
        try:
            document = json.loads(data)
        except (ValueError, UnicodeDecodeError):
            raise CastError("is neither a GLB nor glTF JSON", where) from None
    buffers = []
    for index, buffer in enumerate(document.get("buffers", [])):
        uri = buffer.get("uri")
        if uri is None:
            if chunk is None:
                raise CastError(f"buffer {index} has no uri and the file has no BIN chunk", where)
            buffers.append(chunk)
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            target = path.parent / uri
            if not target.is_file():
                raise CastError(f"buffer {index} names {uri}, which does not exist beside the file", where)
            buffers.append(target.read_bytes())
    return document, buffers


def _accessor(document, buffers, index, where) -> np.ndarray:
    """Return accessor ``index`` as a (count, width) array (normalised integers as float)."""
    accessor = document["accessors"][index]
    if "sparse" in accessor or "bufferView" not in accessor:
        raise CastError(f"accessor {index} is sparse or has no bufferView; re-export without sparse accessors", where)
    view = document["bufferViews"][accessor["bufferView"]]
    dtype = np.dtype(_COMPONENTS[accessor["componentType"]])
    width = _WIDTHS[accessor["type"]]
    count = accessor["count"]
    stride = view.get("byteStride") or dtype.itemsize * width
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    raw = np.frombuffer(buffers[view["buffer"]], dtype=np.uint8, count=stride * (count - 1) + dtype.itemsize * width,
                        offset=start)
    rows = np.lib.stride_tricks.as_strided(raw, shape=(count, dtype.itemsize * width), strides=(stride, 1))
    values = np.ascontiguousarray(rows).view(dtype).reshape(count, width)
    if accessor.get("normalized"):
        return values.astype(np.float64) / np.iinfo(dtype).max
    return values


def _node_matrix(node) -> np.ndarray:
    """Return a node's local transform (4, 4), column vectors."""
    if "matrix" in node:
        return np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T
    matrix = np.eye(4)
    x, y, z, w = node.get("rotation", (0.0, 0.0, 0.0, 1.0))
    matrix[:3, :3] = quat_to_matrix(np.array([w, x, y, z], dtype=np.float64)) * np.asarray(node.get("scale", (1, 1, 1)))
    matrix[:3, 3] = node.get("translation", (0.0, 0.0, 0.0))
    return matrix


def _world_matrices(document) -> tuple[np.ndarray, np.ndarray]:
    """Return every node's world transform (N, 4, 4) and parent index (N,), -1 for scene roots."""
    nodes = document.get("nodes", [])
    parents = np.full(len(nodes), -1, dtype=np.int64)
    for index, node in enumerate(nodes):
        for child in node.get("children", []):
            parents[child] = index
    world = np.empty((len(nodes), 4, 4))
    done = np.zeros(len(nodes), dtype=bool)

    def resolve(index):
        chain = []
        while index >= 0 and not done[index]:
            chain.append(index)
            index = parents[index]
        for node in reversed(chain):
            local = _node_matrix(nodes[node])
            world[node] = local if parents[node] < 0 else world[parents[node]] @ local
            done[node] = True

    for index in range(len(nodes)):
        resolve(index)
    return world, parents


def _skin_frame(document, buffers, skin, world, where) -> tuple[np.ndarray, np.ndarray]:
    """Return a skin's inverse bind matrices (J, 4, 4) and its mesh space -> our frame (4, 4)."""
    joints = skin["joints"]
    inverse_bind = (_accessor(document, buffers, skin["inverseBindMatrices"], where).reshape(-1, 4, 4)
                    .transpose(0, 2, 1).astype(np.float64) if "inverseBindMatrices" in skin
                    else np.repeat(np.eye(4)[None], len(joints), axis=0))
    axes = np.eye(4)
    axes[:3, :3] = Y_UP_TO_Z_UP
    # Mesh space -> world, from the first joint at rest (where its rest pose is its bind pose).
    return inverse_bind, axes @ world[joints[0]] @ inverse_bind[0]


def _material(document, index) -> AssetMaterial:
    if index is None:
        return AssetMaterial("Default", (0.8, 0.8, 0.8), 0.6)
    material = document.get("materials", [])[index]
    pbr = material.get("pbrMetallicRoughness", {})
    colour = tuple(float(c) for c in pbr.get("baseColorFactor", (1.0, 1.0, 1.0, 1.0))[:3])
    return AssetMaterial(material.get("name") or f"Material_{index}", colour, float(pbr.get("roughnessFactor", 1.0)))


def read_gltf_asset(path: Path) -> RiggedAsset:
    """Return the character of a glTF/GLB file (its rig's skin and meshes), Z-up, metres."""
    path = Path(path)
    where = str(path)
    try:
        document, buffers = _load(path)
    except (ValueError, struct.error) as error:
        raise CastError(f"is not a readable glTF/GLB ({error})", where) from None
    # Extensions a file requires change how its data reads (Draco, meshopt, quantised positions):
    # refuse them by name rather than misread the buffers. Material extensions only add looks.
    unread = sorted(e for e in document.get("extensionsRequired", []) if not e.startswith("KHR_materials_")
                    and e not in ("KHR_texture_transform",))
    if unread:
        raise CastError(f"requires glTF extensions this reader does not read ({', '.join(unread)}); re-export "
                        "without mesh compression or quantisation", where)
    skins = document.get("skins", [])
    if not skins:
        raise CastError("has no skin: export the character with its armature and skin weights", where)
    # The skin with the most joints is the rig; meshes of other skins over its joints join it.
    main = max(range(len(skins)), key=lambda k: len(skins[k]["joints"]))
    joints = list(skins[main]["joints"])
    world, node_parents = _world_matrices(document)
    inverse_bind, to_ours = _skin_frame(document, buffers, skins[main], world, where)
    bind_world = to_ours @ np.linalg.inv(inverse_bind)
    joint_set = {node: i for i, node in enumerate(joints)}
    frames = {}
    for k, other in enumerate(skins):
        if all(node in joint_set for node in other["joints"]):
            frames[k] = (np.array([joint_set[node] for node in other["joints"]]),
                         _skin_frame(document, buffers, other, world, where)[1])
    parents = []
    for node in joints:
        parent = node_parents[node]
        while parent >= 0 and parent not in joint_set:
            parent = node_parents[parent]
        parents.append(joint_set.get(parent, -1))
    names = [document["nodes"][node].get("name") or f"joint_{node}" for node in joints]

    vertices, faces, indices, weights, face_materials, materials = [], [], [], [], [], []
    offset, shared = 0, {}
    for node in document.get("nodes", []):
        if node.get("skin") not in frames or "mesh" not in node:
            continue
        remap, mesh_to_ours = frames[node["skin"]]
        for primitive in document["meshes"][node["mesh"]]["primitives"]:
            if primitive.get("mode", _TRIANGLES) != _TRIANGLES:
                continue
            attributes = primitive["attributes"]
            if "JOINTS_0" not in attributes or "WEIGHTS_0" not in attributes:
                raise CastError(f"mesh {node.get('name', node['mesh'])!r} has no JOINTS_0/WEIGHTS_0: it is not skinned",
                                where)
            triangles = (_accessor(document, buffers, primitive["indices"], where).reshape(-1, 3).astype(np.int64)
                         if "indices" in primitive else None)
            face_materials.append(np.full(len(triangles) if triangles is not None else 0, len(materials), np.int32))
            materials.append(_material(document, primitive.get("material")))
            # Primitives that share their vertex accessors (one per material) share the vertices.
            key = (node.get("mesh"), node["skin"], tuple(sorted(attributes.items())))
            if key in shared and triangles is not None:
                faces.append(triangles + shared[key])
                continue
            points = _accessor(document, buffers, attributes["POSITION"], where).astype(np.float64)
            count = len(points)
            if triangles is None:
                triangles = np.arange(count).reshape(-1, 3)
                face_materials[-1] = np.full(len(triangles), len(materials) - 1, np.int32)
            shared[key] = offset
            sets = sorted(int(k.split("_")[1]) for k in attributes if k.startswith("JOINTS_"))
            indices.append(remap[np.concatenate([_accessor(document, buffers, attributes[f"JOINTS_{s}"], where)
                                                 for s in sets], axis=1).astype(np.int64)])
            weights.append(np.concatenate([_accessor(document, buffers, attributes[f"WEIGHTS_{s}"], where)
                                           for s in sets], axis=1).astype(np.float64))
            vertices.append((mesh_to_ours @ np.c_[points, np.ones(count)].T).T[:, :3])
            faces.append(triangles + offset)
            offset += count
    if not vertices:
        raise CastError("no triangle mesh uses the skin: the character has no skinned mesh", where)
    width = max(w.shape[1] for w in weights)
    pad = lambda blocks: np.concatenate([np.pad(b, ((0, 0), (0, width - b.shape[1]))) for b in blocks])  # noqa: E731
    return sorted_asset(path, names, parents, bind_world, np.concatenate(vertices), np.concatenate(faces),
                        pad(indices), pad(weights), np.concatenate(face_materials), materials)
