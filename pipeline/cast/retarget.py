"""Retarget a pose onto another skeleton by joint names, with rest-pose compensation.

Each mapped joint keeps its *world* rotation relative to its rest pose:
``W_dst = D @ W_dst_rest`` with ``D = W_src @ inv(W_src_rest)``, so two
skeletons whose rest poses differ (A-pose vs T-pose, other bone axes) move
alike. Unmapped target joints keep their rest local rotations. The root
translation is scaled by the ratio of rest hip heights.

Use with ``pipeline.usdio.skel``: ``read_animation`` -> ``retarget`` ->
``write_animation`` onto the target skeleton's animation prim.
"""

import numpy as np

from pipeline.body.quaternion import matrix_to_quat, quat_to_matrix
from pipeline.errors import CastError


def canonical_joint_name(name: str) -> str:
    """Return a joint name without path or rig namespace: ``Hips/.../mixamorig:LeftArm`` -> ``LeftArm``."""
    name = name.rsplit("/", 1)[-1]
    for prefix in ("mixamorig:", "mixamorig_", "mixamorig"):
        if name.startswith(prefix):
            return name[len(prefix):]
    return name.rsplit(":", 1)[-1]


def default_name_map(source_joints, target_joints) -> dict:
    """Return {source index: target index} for joints whose canonical (mixamo) names agree."""
    target_index = {canonical_joint_name(name): i for i, name in enumerate(target_joints)}
    return {i: target_index[canonical_joint_name(name)] for i, name in enumerate(source_joints)
            if canonical_joint_name(name) in target_index}


def _world_rest(parents, rest_local):
    world = np.array(rest_local, dtype=np.float64)
    for joint in range(1, len(parents)):
        world[joint] = world[parents[joint]] @ world[joint]
    return world


def _parents(joint_paths):
    index = {path: i for i, path in enumerate(joint_paths)}
    parents = [index.get(path.rsplit("/", 1)[0], -1) if "/" in path else -1 for path in joint_paths]
    if parents[0] != -1 or any(p >= i for i, p in enumerate(parents)):
        raise CastError("joints must be UsdSkel paths, parents before children, one root first", where="retarget")
    return np.array(parents)


def retarget(source_joints, source_rest_local, local_rotations, root_translation,
             target_joints, target_rest_local, name_map=None, axes=None):
    """Return the pose of a target skeleton that reproduces a source animation.

    Parameters
    ----------
    source_joints : sequence of str
        J UsdSkel joint paths of the source skeleton (ours: ``body.joint_paths``).
    source_rest_local : (J, 4, 4) float
        Source rest local transforms (column-vector convention).
    local_rotations : (T, J, 4) float
        Source local rotations (w, x, y, z).
    root_translation : (T, 3) float
        Source root joint position, metres.
    target_joints : sequence of str
        K UsdSkel joint paths of the target skeleton.
    target_rest_local : (K, 4, 4) float
        Target rest local transforms (column-vector convention).
    name_map : dict[str, str], optional
        Source joint name (path or last element) -> target joint name; default
        matches mixamo names ignoring namespaces (``mixamorig:``, ``mixamorig_``).
    axes : (3, 3) float, optional
        Rotation from our skeleton space (Z-up, facing -Y) to the target's
        skeleton space (e.g. Y-up); default identity.

    Returns
    -------
    local_rotations : (T, K, 4) float64
    root_translation : (T, 3) float64
        The target root joint's position, in the target's skeleton space.
    """
    source_parents, target_parents = _parents(source_joints), _parents(target_joints)
    if name_map is None:
        mapping = default_name_map(source_joints, target_joints)
    else:
        source_lookup = {name: i for i, path in enumerate(source_joints) for name in (path, path.rsplit("/", 1)[-1])}
        target_lookup = {name: i for i, path in enumerate(target_joints) for name in (path, path.rsplit("/", 1)[-1])}
        missing = [n for pair in name_map.items() for n, table in zip(pair, (source_lookup, target_lookup)) if n not in table]
        if missing:
            raise CastError(f"name map names unknown joints: {missing}", where="retarget")
        mapping = {source_lookup[s]: target_lookup[t] for s, t in name_map.items()}
    if 0 not in mapping or mapping[0] != 0:
        raise CastError("the name map must map the source root onto the target root", where="retarget")
    axes = np.eye(3) if axes is None else np.asarray(axes, dtype=np.float64)

    source_rest_world = _world_rest(source_parents, source_rest_local)[:, :3, :3]
    target_rest_world = _world_rest(target_parents, target_rest_local)
    local = quat_to_matrix(np.asarray(local_rotations, dtype=np.float64))
    frames = len(local)
    source_world = np.empty_like(local)
    source_world[:, 0] = local[:, 0]
    for joint in range(1, len(source_parents)):
        source_world[:, joint] = source_world[:, source_parents[joint]] @ local[:, joint]

    target_local = np.broadcast_to(np.asarray(target_rest_local, dtype=np.float64)[:, :3, :3], (frames, len(target_parents), 3, 3)).copy()
    target_world = np.empty_like(target_local)
    inverse_map = {t: s for s, t in mapping.items()}
    for joint in range(len(target_parents)):
        parent_world = target_world[:, target_parents[joint]] if joint else np.eye(3)
        if joint in inverse_map:
            s = inverse_map[joint]
            delta = axes @ source_world[:, s] @ source_rest_world[s].T @ axes.T
            target_world[:, joint] = delta @ target_rest_world[joint, :3, :3]
            target_local[:, joint] = np.swapaxes(parent_world, -1, -2) @ target_world[:, joint]
        else:
            target_world[:, joint] = parent_world @ target_local[:, joint]

    source_rest_root = _world_rest(source_parents, source_rest_local)[0, :3, 3]
    target_rest_root = target_rest_world[0, :3, 3]
    up = axes @ np.array([0.0, 0.0, 1.0])
    scale = float(target_rest_root @ up) / float((axes @ source_rest_root) @ up)
    offset = (np.asarray(root_translation, dtype=np.float64) - source_rest_root) @ axes.T
    return matrix_to_quat(target_local), target_rest_root + scale * offset
