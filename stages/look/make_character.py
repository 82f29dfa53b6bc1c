"""Write ``stages/look/own_character.glb`` (and ``.fbx``): a brought character whose rig is not ours.

Made here, from anny's bundled ``game_engine`` rig (53 joints named the game-engine way:
``Root``, ``pelvis``, ``spine_01``, ``thigh_l``, ``calf_l``, ``ball_l``, ``index_01_l``, ...; its
own skin weights), on a body of other proportions than the default cast's, posed in a
T-pose (arms straight out, our rest pose is an A-pose), written Y-up in centimetres under a
0.01-scaled ``Armature`` node, as a glTF exporter of an FBX rig writes it. Four materials:
skin, shirt, trousers, shoes, and a hair colour on the scalp. The FBX beside it is the
same character through Blender's glTF importer and FBX exporter (Blender stamps the FBX with its
creation time, so only the GLB is byte-for-byte deterministic).

    python stages/look/make_character.py [out.glb]

The first run builds anny's data cache for that rig (a few minutes).
"""
from __future__ import annotations

import json
import os
import struct
import sys
from pathlib import Path

import numpy as np

from pipeline.body.anny_source import cache_dir
from pipeline.body.normals import vertex_normals
from pipeline.body.quaternion import matrix_to_quat, quat_to_matrix, rigid_inverse, rotation_between

PHENOTYPE = {"gender": 0.2, "age": 0.75, "muscle": 0.7, "weight": 0.7, "height": 0.55, "proportions": 0.85}
#: Z-up (ours, anny's) to glTF's Y-up: (x, y, z) -> (x, z, -y).
Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
CENTIMETRES = 100.0
MATERIALS = (("Skin", (0.62, 0.42, 0.30), 0.5), ("Shirt", (0.10, 0.45, 0.40), 0.85),
             ("Trousers", (0.35, 0.30, 0.22), 0.9), ("Shoes", (0.45, 0.12, 0.08), 0.4),
             ("Hair", (0.06, 0.05, 0.04), 0.6))


def anny_game_engine_body():
    """Return anny's rest body on the game_engine rig: names, parents, bone poses (J, 4, 4),
    vertices (V, 3), faces (F, 3), bone indices and weights (V, K); Z-up, metres, faces -Y."""
    import torch

    os.environ.setdefault("ANNY_CACHE_DIR", str(cache_dir()))
    import anny
    import anny.paths

    anny.paths.set_anny_cache_path(os.environ["ANNY_CACHE_DIR"])
    model = anny.Anny(rig="game_engine", topology="anny", pose_parameterization="local-ref", skinning_method="lbs")
    with torch.no_grad():
        out = model(phenotype_kwargs={k: torch.tensor([v], dtype=model.dtype) for k, v in PHENOTYPE.items()})
    parents = np.array(model.bone_parents, dtype=np.int64)
    parents[0] = -1
    return (list(model.bone_labels), parents, out["rest_bone_poses"][0].numpy().astype(np.float64),
            out["rest_vertices"][0].numpy().astype(np.float64), model.get_triangular_faces().numpy(),
            model.vertex_bone_indices.numpy(), model.vertex_bone_weights.numpy())


def t_pose(names, parents, bones, vertices, indices, weights):
    """Return bones and vertices with the arms straight out sideways (upper and lower arm along +-X)."""
    local = bones.copy()
    local[1:] = rigid_inverse(bones[parents[1:]]) @ bones[1:]
    posed = np.empty_like(bones)
    turns = {names.index(f"{part}_{s}"): (names.index(f"{child}_{s}"), np.array([sign, 0.0, 0.0]))
             for s, sign in (("l", 1.0), ("r", -1.0)) for part, child in (("upperarm", "lowerarm"), ("lowerarm", "hand"))}
    for j in range(len(names)):
        posed[j] = bones[j] if parents[j] < 0 else posed[parents[j]] @ local[j]
        if j in turns:
            child, wanted = turns[j]
            follow = posed[j] @ rigid_inverse(bones[j])
            current = (follow @ np.append(bones[child, :3, 3], 1.0))[:3] - posed[j, :3, 3]
            posed[j, :3, :3] = quat_to_matrix(rotation_between(current, wanted)) @ posed[j, :3, :3]
    blended = np.einsum("vk,vkij->vij", weights, (posed @ rigid_inverse(bones))[indices])
    return posed, np.einsum("vij,vj->vi", blended[:, :3, :3], vertices) + blended[:, :3, 3]


def face_materials(names, bones, vertices, faces, indices, weights):
    """Return an index into ``MATERIALS`` per face, from the face's dominant bone (and the scalp)."""
    dominant = indices[np.arange(len(vertices)), np.argmax(weights, axis=1)]
    bone = np.array([names[b].rsplit("_", 1)[0] if names[b].endswith(("_l", "_r")) else names[b] for b in dominant])
    shirt = np.isin(bone, ["spine_01", "spine_02", "spine_03", "clavicle", "upperarm"])
    trousers = np.isin(bone, ["pelvis", "thigh", "calf", "Root"])
    shoes = np.isin(bone, ["foot", "ball"])
    head = bones[names.index("head"), :3, 3]
    hair = (bone == "head") & (vertices[:, 2] > head[2] + 0.075) & (vertices[:, 1] > head[1] - 0.07)
    per_vertex = np.select([hair, shirt, trousers, shoes], [4, 1, 2, 3], 0)
    # A face takes its most common vertex material (ties: the lowest index).
    votes = per_vertex[faces]
    counts = np.stack([(votes == m).sum(axis=1) for m in range(len(MATERIALS))], axis=1)
    return np.argmax(counts, axis=1)


def _pack(chunks, data, values, target=None):
    """Append ``values`` as a bufferView + accessor; return the accessor's index."""
    values = np.ascontiguousarray(values)
    while len(data) % 4:
        data.append(0)
    view = {"buffer": 0, "byteOffset": len(data), "byteLength": values.nbytes}
    if target:
        view["target"] = target
    data.extend(values.tobytes())
    chunks["bufferViews"].append(view)
    kinds = {1: "SCALAR", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
    width = 1 if values.ndim == 1 else values.shape[1]
    types = {np.dtype(np.float32): 5126, np.dtype(np.uint8): 5121, np.dtype(np.uint16): 5123, np.dtype(np.uint32): 5125}
    accessor = {"bufferView": len(chunks["bufferViews"]) - 1, "componentType": types[values.dtype],
                "count": len(values), "type": kinds[width]}
    if values.dtype == np.float32 and width == 3:
        accessor["min"] = values.min(axis=0).tolist()
        accessor["max"] = values.max(axis=0).tolist()
    chunks["accessors"].append(accessor)
    return len(chunks["accessors"]) - 1


def write_glb(path: Path) -> Path:
    """Build the character and write it as a GLB at ``path``."""
    names, parents, bones, vertices, faces, indices, weights = anny_game_engine_body()
    bones, vertices = t_pose(names, parents, bones, vertices, indices, weights)
    materials = face_materials(names, bones, vertices, faces, indices, weights)
    # The soles on the floor, then Y-up centimetres.
    lift = np.array([0.0, 0.0, -vertices[:, 2].min()])
    vertices = (vertices + lift) @ Z_UP_TO_Y_UP.T * CENTIMETRES
    axes = np.eye(4)
    axes[:3, :3] = Z_UP_TO_Y_UP
    bones = axes @ bones
    bones[:, :3, 3] = (bones[:, :3, 3] + lift @ Z_UP_TO_Y_UP.T) * CENTIMETRES
    normals = vertex_normals(vertices, faces)
    slots = 8
    order = np.argsort(-weights, axis=1, kind="stable")[:, :slots]
    joint_slots = np.zeros((len(vertices), slots), dtype=np.uint8)
    weight_slots = np.zeros((len(vertices), slots), dtype=np.float32)
    joint_slots[:, :order.shape[1]] = np.take_along_axis(indices, order, axis=1)
    weight_slots[:, :order.shape[1]] = np.take_along_axis(weights, order, axis=1)
    weight_slots /= weight_slots.sum(axis=1, keepdims=True)
    joint_slots[weight_slots == 0] = 0

    chunks = {"bufferViews": [], "accessors": []}
    data = bytearray()
    position = _pack(chunks, data, vertices.astype(np.float32), 34962)
    normal = _pack(chunks, data, normals.astype(np.float32), 34962)
    joints = [_pack(chunks, data, joint_slots[:, k:k + 4], 34962) for k in (0, 4)]
    skin_weights = [_pack(chunks, data, weight_slots[:, k:k + 4], 34962) for k in (0, 4)]
    primitives = []
    for material in range(len(MATERIALS)):
        triangles = faces[materials == material].reshape(-1).astype(np.uint32)
        if len(triangles):
            primitives.append({"attributes": {"POSITION": position, "NORMAL": normal, "JOINTS_0": joints[0],
                                              "JOINTS_1": joints[1], "WEIGHTS_0": skin_weights[0],
                                              "WEIGHTS_1": skin_weights[1]},
                               "indices": _pack(chunks, data, triangles, 34963), "material": material})
    inverse_bind = np.linalg.inv(bones).transpose(0, 2, 1).reshape(-1, 16).astype(np.float32)
    ibm = _pack(chunks, data, inverse_bind)
    local = bones.copy()
    local[1:] = rigid_inverse(bones[parents[1:]]) @ bones[1:]
    joint_nodes = []
    for j, name in enumerate(names):
        w, x, y, z = matrix_to_quat(local[j, :3, :3])
        node = {"name": name, "translation": local[j, :3, 3].tolist(), "rotation": [x, y, z, w]}
        children = [2 + c for c in np.flatnonzero(parents == j)]
        if children:
            node["children"] = [int(c) for c in children]
        joint_nodes.append(node)
    document = {
        "asset": {"version": "2.0", "generator": "crafter-stage stages/look/make_character.py"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "Armature", "scale": [0.01, 0.01, 0.01], "children": [2]},
                  {"name": "Body", "mesh": 0, "skin": 0}] + joint_nodes,
        "meshes": [{"name": "Body", "primitives": primitives}],
        "skins": [{"name": "Armature", "joints": list(range(2, 2 + len(names))), "inverseBindMatrices": ibm,
                   "skeleton": 2}],
        "materials": [{"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(colour) + [1.0],
                                                              "metallicFactor": 0.0, "roughnessFactor": roughness},
                       "doubleSided": False} for name, colour, roughness in MATERIALS],
        "buffers": [{"byteLength": len(data)}], **chunks,
    }
    while len(data) % 4:
        data.append(0)
    document["buffers"][0]["byteLength"] = len(data)
    text = json.dumps(document, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(data), b"BIN\x00") + bytes(data)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    return path


if __name__ == "__main__":
    from pipeline.cast.blender_convert import convert

    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("own_character.glb")
    print(write_glb(target))
    print(convert("glb_to_fbx", target.resolve(), target.resolve().with_suffix(".fbx")))
