"""BVH (Biovision hierarchy): one character's skeleton and motion as mocap tools read it.

What we write, as most mocap tools expect:

- ``HIERARCHY``: every joint, parents before children, named as :func:`rig.export_names`
  says (mixamo names by default). ``OFFSET`` is the joint's position relative to its
  parent in the rest pose (our A-pose), in the output unit and axes; the root's is zero
  (its position is all in its channels, which readers agree on). Leaves get an
  ``End Site`` that continues the last bone by its own length.
- Channels: the root ``Xposition Yposition Zposition Zrotation Xrotation Yrotation``,
  every other joint ``Zrotation Xrotation Yrotation`` — rotation order ZXY, Euler angles in
  degrees, ``R = Rz · Rx · Ry`` acting on column vectors (the CMU convention).
- Zero rotations everywhere give the rest pose with every joint frame aligned with the
  world axes: a joint's channels are its world rotation relative to its rest world
  rotation, taken relative to its parent's.
- ``MOTION``: one line per exported frame, ``Frame Time`` = 1 / the shot's frame rate.

Units default to centimetres and Y-up (our Z-up stage turned -90° about X, characters
facing +Z); ``units`` and ``up`` choose metres/millimetres and Z-up.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from pipeline.exchange.rig import UNITS_M, UP_AXES, ExportCharacter, ExportError
from pipeline.usdio.atomic import write_text

ROTATION_ORDER = "ZXY"
_ROTATION_CHANNELS = " ".join(f"{axis}rotation" for axis in ROTATION_ORDER)


def bvh_channels(character: ExportCharacter, units: str = "cm", up: str = "y"):
    """Return the BVH offsets and per-frame channel values of a character.

    Parameters
    ----------
    character : ExportCharacter
    units : {"cm", "m", "mm"}
    up : {"y", "z"}

    Returns
    -------
    offsets : (J, 3) float64
        Rest offsets from the parent, output units and axes (the root's is zero).
    root_position : (F, 3) float64
        Root joint position per frame, output units and axes.
    euler_degrees : (F, J, 3) float64
        Per joint, the angles of ``ROTATION_ORDER`` (Z, X, Y), degrees.
    """
    axes, scale = UP_AXES[up], 1.0 / UNITS_M[units]
    parents = character.animation.parents
    rest = character.rest_world_transforms()
    world = character.world_transforms()
    # A joint's BVH frame is world-aligned at rest: its rotation is world @ rest_world^T,
    # expressed in the output axes and then relative to its parent's.
    aligned = axes @ world[..., :3, :3] @ np.swapaxes(rest[:, :3, :3], -1, -2) @ axes.T
    local = aligned.copy()
    local[:, 1:] = np.swapaxes(aligned[:, parents[1:]], -1, -2) @ aligned[:, 1:]
    offsets = np.zeros((len(parents), 3))
    offsets[1:] = (rest[1:, :3, 3] - rest[parents[1:], :3, 3]) @ axes.T * scale
    root_position = world[:, 0, :3, 3] @ axes.T * scale
    frames, joints = local.shape[:2]
    euler = Rotation.from_matrix(local.reshape(-1, 3, 3)).as_euler(ROTATION_ORDER, degrees=True)
    return offsets, root_position, euler.reshape(frames, joints, 3)


def _number(value: float) -> str:
    text = f"{value:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def bvh_text(character: ExportCharacter, units: str = "cm", up: str = "y") -> str:
    """Return a character's BVH file as text (see the module docstring for the conventions)."""
    offsets, root_position, euler = bvh_channels(character, units, up)
    parents = character.animation.parents
    if np.count_nonzero(parents < 0) != 1:
        raise ExportError("BVH takes one root joint; this skeleton has several", f"{character.animation.name}/Skel")
    children = {joint: [] for joint in range(len(parents))}
    for joint, parent in enumerate(parents):
        if parent >= 0:
            children[parent].append(joint)
    lines = ["HIERARCHY"]

    def write_joint(joint: int, depth: int) -> None:
        indent = "\t" * depth
        keyword = "ROOT" if parents[joint] < 0 else "JOINT"
        lines.append(f"{indent}{keyword} {character.names[joint]}")
        lines.append(f"{indent}{{")
        lines.append(f"{indent}\tOFFSET {' '.join(_number(v) for v in offsets[joint])}")
        channels = (f"6 Xposition Yposition Zposition {_ROTATION_CHANNELS}" if parents[joint] < 0
                    else f"3 {_ROTATION_CHANNELS}")
        lines.append(f"{indent}\tCHANNELS {channels}")
        for child in children[joint]:
            write_joint(child, depth + 1)
        if not children[joint]:
            lines.append(f"{indent}\tEnd Site")
            lines.append(f"{indent}\t{{")
            lines.append(f"{indent}\t\tOFFSET {' '.join(_number(v) for v in offsets[joint])}")
            lines.append(f"{indent}\t}}")
        lines.append(f"{indent}}}")

    # Channel values follow the hierarchy's depth-first order, which is the joint order
    # only when the skeleton lists its joints depth first; write them in the written order.
    written = []

    def order(joint: int) -> None:
        written.append(joint)
        for child in children[joint]:
            order(child)

    write_joint(0, 0)
    order(0)
    fps = character.animation.fps
    lines += ["MOTION", f"Frames: {len(root_position)}", f"Frame Time: {1.0 / fps:.8f}"]
    for frame in range(len(root_position)):
        values = list(root_position[frame]) + list(euler[frame, written].reshape(-1))
        lines.append(" ".join(_number(v) for v in values))
    return "\n".join(lines) + "\n"


def write_bvh(character: ExportCharacter, path: Path, units: str = "cm", up: str = "y") -> Path:
    """Write a character's BVH file atomically and return its path."""
    return write_text(Path(path), bvh_text(character, units, up))
