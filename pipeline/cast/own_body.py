"""Fit our skeleton into a user's rigged character: a ``BodyModel`` the modules animate unchanged.

The brought mesh is re-posed into our rest pose (its upper and lower limbs turned onto the
directions of ours, so a T-pose rig stands in our A-pose), then our 52 joints are placed
at its joints (the missing ones at our proportions between the found ones), with our rest
joint orientations, so every motion, clip and metric written for our rig plays on it. Its
skin weights move onto our joints through the joint map (a helper bone's weight goes to
the nearest mapped joint above it); the markers are placed on its own mesh by the marker
rules and the collision proxy is ours, moved onto its surface.
"""
from __future__ import annotations

import numpy as np

from pipeline.body.markers import MARKER_NAMES, marker_vertex_ids
from pipeline.body.model import BodyModel, frozen_array
from pipeline.body.normals import vertex_normals
from pipeline.body.quaternion import matrix_to_quat, quat_to_matrix, rigid_inverse, rotation_between
from pipeline.cast.joint_map import map_joints
from pipeline.cast.rigged_asset import RiggedAsset, topological_order
from pipeline.errors import CastError

#: (joint, child) pairs of ours whose bone direction the re-pose matches to our rest pose.
ALIGNED_BONES = tuple((f"{side}{a}", f"{side}{b}") for side in ("Left", "Right")
                      for a, b in (("UpLeg", "Leg"), ("Leg", "Foot"), ("Arm", "ForeArm"), ("ForeArm", "Hand"),
                                   ("Hand", "HandMiddle1")))
#: Joints that keep their world orientation through the re-pose (feet stay flat as authored).
KEEP_WORLD = ("LeftFoot", "RightFoot")
#: Most influences per vertex kept on our joints.
MAX_INFLUENCES = 6
#: Plausible standing heights, metres (outside: wrong units or not a person).
HEIGHT_RANGE_M = (0.5, 2.6)


def _short(name: str) -> str:
    return name.split(":")[-1]


def _face_our_way(asset: RiggedAsset, mapping: dict) -> tuple[np.ndarray, np.ndarray]:
    """Return the asset's joints (J, 4, 4) and vertices (V, 3) turned about Z to face -Y, left at +X."""
    position = asset.bind_world[:, :3, 3]
    left = sum(position[mapping[f"Left{p}"]] - position[mapping[f"Right{p}"]] for p in ("UpLeg", "Arm", "Foot"))
    up = position[mapping["Head"]] - position[mapping["Hips"]]
    if up[2] <= 0.5 * np.linalg.norm(up):
        raise CastError("the head is not above the hips in the bind pose; the file's up axis is not the one it "
                        "declares (glTF is Y-up; set upAxis on a USD stage)", asset.path)
    left[2] = 0.0
    if np.linalg.norm(left) < 1e-6:
        raise CastError("left and right joints coincide; the rig's left/right names are wrong", asset.path)
    angle = -np.arctan2(left[1], left[0])
    turn = np.eye(4)
    turn[:2, :2] = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    return turn @ asset.bind_world, asset.vertices @ turn[:3, :3].T


def _repose(asset, bind, mapping, reference_positions, reference_index):
    """Return rig joint world transforms (J, 4, 4) of the rig in our rest pose."""
    joint_of = {index: name for name, index in mapping.items()}
    children = {mapping[a]: (mapping[b], reference_positions[reference_index[b]] - reference_positions[reference_index[a]])
                for a, b in ALIGNED_BONES if a in mapping and b in mapping}
    local = bind.copy()
    for j in range(len(bind)):
        if asset.parents[j] >= 0:
            local[j] = rigid_inverse(bind[asset.parents[j]]) @ bind[j]
    posed = np.empty_like(bind)
    for j in topological_order(asset.parents):
        parent = asset.parents[j]
        posed[j] = bind[j] if parent < 0 else posed[parent] @ local[j]
        if joint_of.get(j) in KEEP_WORLD:
            posed[j, :3, :3] = bind[j, :3, :3]
        if j in children:
            child, wanted = children[j]
            follow = posed[j] @ rigid_inverse(bind[j])
            current = (follow @ np.append(bind[child, :3, 3], 1.0))[:3] - posed[j, :3, 3]
            posed[j, :3, :3] = quat_to_matrix(rotation_between(current, wanted)) @ posed[j, :3, :3]
    return posed


def _our_joint_positions(reference: BodyModel, mapped_positions: dict) -> np.ndarray:
    """Return (J, 3) positions of our joints: the mapped ones as given, the others at our proportions.

    A missing joint between two found ones (``Spine1`` between ``Spine`` and ``Spine2``) sits
    where ours sits between them, scaled along the segment; a missing end (fingers, toes)
    keeps our offset from its nearest found ancestor, scaled by the body's size.
    """
    ours = reference.bind_transforms[:, :3, 3]
    names = [_short(n) for n in reference.joint_names]
    parents = reference.parents
    found = {names.index(name): np.asarray(p, dtype=np.float64) for name, p in mapped_positions.items()}
    scale = (np.linalg.norm(found[names.index("Head")] - found[0]) / np.linalg.norm(ours[names.index("Head")] - ours[0]))
    positions = np.zeros_like(ours)
    for j in range(len(names)):
        if j in found:
            positions[j] = found[j]
            continue
        ancestor = parents[j]
        while ancestor not in found:
            ancestor = parents[ancestor]
        below = [d for d in found if d != ancestor and _is_below(parents, d, j)]
        if below:
            d = min(below, key=lambda k: _depth(parents, k))
            a_ours, d_ours = ours[ancestor], ours[d]
            t = np.dot(ours[j] - a_ours, d_ours - a_ours) / max(np.dot(d_ours - a_ours, d_ours - a_ours), 1e-12)
            positions[j] = found[ancestor] + t * (found[d] - found[ancestor])
        else:
            positions[j] = positions[ancestor] + scale * (ours[j] - ours[ancestor])
    return positions


def _depth(parents, j) -> int:
    depth = 0
    while parents[j] >= 0:
        j, depth = parents[j], depth + 1
    return depth


def _is_below(parents, joint, ancestor) -> bool:
    while joint >= 0:
        if joint == ancestor:
            return True
        joint = parents[joint]
    return False


def _transfer_weights(asset, mapping, reference) -> tuple[np.ndarray, np.ndarray]:
    """Return (V, K) indices and weights on our joints from the rig's weights."""
    names = [_short(n) for n in reference.joint_names]
    target = np.zeros(len(asset.joint_names), dtype=np.int64)
    for j in topological_order(asset.parents):
        ours = next((name for name, index in mapping.items() if index == j), None)
        if ours is not None:
            target[j] = names.index(ours)
        else:
            target[j] = target[asset.parents[j]] if asset.parents[j] >= 0 else 0
    dense = np.zeros((len(asset.vertices), len(names)))
    np.add.at(dense, (np.arange(len(asset.vertices))[:, None], target[asset.skin_indices]), asset.skin_weights)
    order = np.argsort(-dense, axis=1, kind="stable")[:, :MAX_INFLUENCES]
    weights = np.take_along_axis(dense, order, axis=1)
    keep = max(int((weights > 1e-6).sum(axis=1).max()), 1)
    indices, weights = order[:, :keep], weights[:, :keep]
    weights = np.where(weights > 1e-6, weights, 0.0)
    indices = np.where(weights > 0, indices, 0)
    return indices.astype(np.int32), (weights / weights.sum(axis=1, keepdims=True)).astype(np.float32)


def _fit_proxy(reference, vertices, faces, indices, weights, bind):
    """Return our collision proxy (P, 3) moved onto the brought body.

    Each proxy vertex follows its joints from our rest skeleton to the fitted one, then sits
    at the brought surface point nearest it among vertices of the same dominant joint, off
    that surface along its normal by as much as it was off ours.
    """
    from scipy.spatial import cKDTree

    ours = reference.bind_transforms
    moved = (bind[:, :3, 3] - ours[:, :3, 3])[reference.proxy_skin_indices]
    proxy = reference.proxy_vertices + np.sum(reference.proxy_skin_weights[..., None] * moved, axis=1)
    reference_normals = vertex_normals(reference.rest_vertices.astype(np.float64), reference.faces)
    nearest_ours = cKDTree(reference.rest_vertices).query(reference.proxy_vertices)[1]
    offset = np.sum((reference.proxy_vertices - reference.rest_vertices[nearest_ours]) * reference_normals[nearest_ours],
                    axis=1)
    normals = vertex_normals(vertices, faces)
    dominant = indices[np.arange(len(vertices)), np.argmax(weights, axis=1)]
    proxy_dominant = reference.proxy_skin_indices[np.arange(len(proxy)), np.argmax(reference.proxy_skin_weights, axis=1)]
    fitted = np.empty_like(proxy, dtype=np.float64)
    everywhere = cKDTree(vertices)
    for joint in np.unique(proxy_dominant):
        rows = np.flatnonzero(proxy_dominant == joint)
        candidates = np.flatnonzero(dominant == joint)
        if len(candidates):
            nearest = candidates[cKDTree(vertices[candidates]).query(proxy[rows])[1]]
        else:
            nearest = everywhere.query(proxy[rows])[1]
        fitted[rows] = vertices[nearest] + offset[rows, None] * normals[nearest]
    return fitted


def fit_own_body(asset: RiggedAsset, reference: BodyModel, gender: float, seed: int,
                 user_map: dict | None = None) -> BodyModel:
    """Return the body of a brought character on our skeleton, in our rest pose, soles on z = 0.

    Parameters
    ----------
    asset : RiggedAsset
    reference : BodyModel
        One of our bodies (its joints, rest orientations, proportions and proxy are the template).
    gender : float
        0 male .. 1 female, as cast.
    seed : int
    user_map : dict[str, str], optional
        Our short joint name -> rig joint name (``pipeline.cast.joint_map.parse_joint_map``).

    Returns
    -------
    BodyModel
        ``joint_names`` are ours; ``rest_vertices``/``faces`` are the asset's, re-posed;
        ``face_regions`` are all 0 (the asset brings its own materials); ``phenotype`` holds
        the gender only.
    """
    names = [_short(n) for n in reference.joint_names]
    mapping = map_joints(asset.joint_names, asset.parents, user_map, names, asset.path)
    bind, vertices = _face_our_way(asset, mapping)
    reference_index = {name: i for i, name in enumerate(names)}
    posed = _repose(asset, bind, mapping, reference.bind_transforms[:, :3, 3], reference_index)
    skinning = posed @ rigid_inverse(bind)
    blended = np.einsum("vk,vkij->vij", asset.skin_weights, skinning[asset.skin_indices])
    vertices = np.einsum("vij,vj->vi", blended[:, :3, :3], vertices) + blended[:, :3, 3]
    height = float(np.ptp(vertices[:, 2]))
    if not HEIGHT_RANGE_M[0] <= height <= HEIGHT_RANGE_M[1]:
        raise CastError(f"the character stands {height:.3f} m tall after unit conversion; expected "
                        f"{HEIGHT_RANGE_M[0]}-{HEIGHT_RANGE_M[1]} m: are its units declared (metersPerUnit, "
                        "node scale)?", asset.path)
    positions = _our_joint_positions(reference, {name: posed[index, :3, 3] for name, index in mapping.items()})
    shift = np.array([-positions[0, 0], -positions[0, 1], -vertices[:, 2].min()])
    positions += shift
    vertices = (vertices + shift).astype(np.float32)
    bind_ours = np.array(reference.bind_transforms, dtype=np.float64)
    bind_ours[:, :3, 3] = positions
    local = bind_ours.copy()
    local[1:] = rigid_inverse(bind_ours[reference.parents[1:]]) @ bind_ours[1:]
    indices, weights = _transfer_weights(asset, mapping, reference)
    try:
        markers = marker_vertex_ids(vertices, indices, weights, positions, names)
    except CastError as error:
        raise CastError(f"the markers cannot be placed on the mesh ({error}); weight the hands, feet and head "
                        "to their own joints", asset.path) from None
    proxy = _fit_proxy(reference, vertices.astype(np.float64), asset.faces, indices, weights, bind_ours)
    return BodyModel(
        gender=float(gender), seed=int(seed), phenotype={"gender": float(gender)},
        height_m=float(vertices[:, 2].max()), lift_m=0.0,
        joint_names=reference.joint_names, joint_tokens=reference.joint_tokens,
        parents=reference.parents, bind_transforms=frozen_array(bind_ours, np.float64),
        rest_local_transforms=frozen_array(local, np.float64),
        rest_local_rotations=frozen_array(matrix_to_quat(local[:, :3, :3]), np.float64),
        rest_local_translations=frozen_array(local[:, :3, 3], np.float64),
        rest_vertices=frozen_array(vertices, np.float32), faces=frozen_array(asset.faces, np.int32),
        skin_indices=frozen_array(indices, np.int32), skin_weights=frozen_array(weights, np.float32),
        proxy_vertices=frozen_array(proxy, np.float32), proxy_faces=reference.proxy_faces,
        proxy_skin_indices=reference.proxy_skin_indices, proxy_skin_weights=reference.proxy_skin_weights,
        marker_names=tuple(MARKER_NAMES), marker_vertices=frozen_array(markers, np.int32),
        face_regions=frozen_array(np.zeros(len(asset.faces)), np.int8))
