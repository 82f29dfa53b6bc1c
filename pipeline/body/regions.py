"""Clothing regions of the body mesh (hair, skin, shirt, trousers, shoes), from geometry.

anny ships no clothes, so regions come from the rest mesh: each triangle is
labelled by its vertices' dominant skinning joints and heights relative to rest
landmarks (waist line, collar, sleeve end, hairline, shoe top). The seed picks
the cut per character (short or long sleeves, hair length), so a cast varies.
"""

import numpy as np

REGION_NAMES = ("hair", "skin", "shirt", "trousers", "shoes")
HAIR, SKIN, SHIRT, TROUSERS, SHOES = range(len(REGION_NAMES))


def face_regions(vertices, faces, skin_indices, skin_weights, joint_positions, joint_names, seed):
    """Return the region index (into ``REGION_NAMES``) of every body triangle.

    Parameters
    ----------
    vertices : (V, 3) float
        Rest body mesh, metres (A-pose, faces -Y).
    faces : (F, 3) int
    skin_indices, skin_weights : (V, K) int, (V, K) float
    joint_positions : (J, 3) float
        Rest joint positions, metres.
    joint_names : list[str]
        J short joint names (``Hips``, ``LeftFoot``, ...).
    seed : int
        Picks the cut: sleeve length and hair length.

    Returns
    -------
    (F,) int8
    """
    rng = np.random.default_rng([int(seed), 4242])
    long_sleeves = bool(rng.random() < 0.5)
    hair_drop = float(rng.uniform(0.0, 1.0))  # 0 short hair .. 1 hair down to the nape
    index = {name: i for i, name in enumerate(joint_names)}
    joint = lambda name: joint_positions[index[name]]  # noqa: E731

    vertices = np.asarray(vertices, dtype=np.float64)
    centroids = vertices[faces].mean(axis=1)
    dominant = np.asarray(skin_indices)[np.arange(len(vertices)), np.argmax(skin_weights, axis=1)]
    # A triangle belongs to the segment most of its vertices belong to.
    face_joint = _majority(dominant[faces])
    names = np.array(joint_names)[face_joint]
    x, y, z = centroids.T

    labels = np.full(len(faces), SHIRT, dtype=np.int8)
    is_hand = np.char.find(names.astype(str), "Hand") >= 0
    is_forearm = np.char.endswith(names.astype(str), "ForeArm")
    is_leg = np.isin(names, ["LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg"])
    is_foot = np.isin(names, ["LeftFoot", "RightFoot", "LeftToeBase", "RightToeBase"])
    is_head = names == "Head"
    is_neck = names == "Neck"

    waist_z = 0.5 * (joint("Hips")[2] + joint("Spine")[2]) + 0.02
    below_waist = (z < waist_z) & ~is_hand & ~is_forearm
    labels[below_waist | is_leg] = TROUSERS
    ankle_z = 0.5 * (joint("LeftFoot")[2] + joint("RightFoot")[2])
    labels[is_foot | ((z < ankle_z + 0.03) & (is_leg | is_foot))] = SHOES

    labels[is_hand] = SKIN
    if not long_sleeves:
        labels[is_forearm] = SKIN
        for side in ("Left", "Right"):
            # Short sleeves end a third of the way down the upper arm.
            shoulder, elbow = joint(side + "Arm"), joint(side + "ForeArm")
            axis = (elbow - shoulder) / np.linalg.norm(elbow - shoulder)
            past = (centroids - shoulder) @ axis > 0.4 * np.linalg.norm(elbow - shoulder)
            labels[past & (names == side + "Arm")] = SKIN
    else:
        for side in ("Left", "Right"):
            # Long sleeves stop 3 cm short of the wrist.
            elbow, wrist = joint(side + "ForeArm"), joint(side + "Hand")
            axis = (wrist - elbow) / np.linalg.norm(wrist - elbow)
            past = (centroids - elbow) @ axis > np.linalg.norm(wrist - elbow) - 0.03
            labels[past & (names == side + "ForeArm")] = SKIN

    neck, head = joint("Neck"), joint("Head")
    collar_z = neck[2] - 0.01
    labels[(is_neck | is_head) & (z > collar_z)] = SKIN
    # A round neckline: up to 5 cm below the collar at the front, rising to it 8.5 cm to each side.
    neckline = collar_z - 0.05 * np.clip(1 - ((x - neck[0]) / 0.085) ** 2, 0.0, 1.0)
    front_collar = (z > neckline) & (y < neck[1]) & ~is_hand
    labels[front_collar & (labels == SHIRT)] = SKIN

    top = vertices[dominant == index["Head"], 2].max()
    head_height = top - head[2]
    # Hairline: high on the forehead, lower towards the back, down to the nape for long hair.
    front_line = head[2] + 0.78 * head_height
    back_line = head[2] + (0.45 - 0.45 * hair_drop) * head_height
    depth = np.clip((y - (head[1] - 0.10)) / 0.16, 0.0, 1.0)  # 0 at the forehead .. 1 at the back
    hairline = front_line + (back_line - front_line) * depth
    ears = np.abs(x - head[0]) > 0.062
    labels[is_head & (z > hairline) & ~(ears & (z < head[2] + 0.6 * head_height))] = HAIR
    return labels


def _majority(rows):
    """Return the most common value in each row of a (F, 3) int array (the first on a tie)."""
    a, b, c = rows.T
    return np.where(b == c, b, a)
