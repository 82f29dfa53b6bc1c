"""DeepMimic motion-capture clips from the ``pybullet`` wheel, read as joint positions.

The wheel (zlib licence) ships the DeepMimic clips under ``pybullet_data/data/motions``
(``humanoid3d_walk.txt``, ``walker/0walk_forward.txt``, ...): JSON frames of
``[dt, root xyz (3, y up), root quaternion (w x y z), chest (4), neck (4), right hip (4),
right knee (1, radians, negative flexes), right ankle (4), right shoulder (4), right elbow (1),
left hip (4), left knee (1), left ankle (4), left shoulder (4), left elbow (1)]`` for the
13-link ``humanoid/humanoid.urdf`` loaded at ``globalScaling = 0.25``. They are the
reference our gait is measured against (``bench/naturalness.py``, ``tests/motion/test_gait.py``).

``pybullet`` is an optional dependency (the ``test`` extra): only this module needs it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.body.quaternion import quat_multiply, quat_rotate, quat_to_matrix
from pipeline.errors import MotionError

#: The two walk cycles of the wheel (issue 14).
WALK_CLIPS = ("humanoid3d_walk.txt", "walker/0walk_forward.txt")
#: ``humanoid.urdf`` is loaded at this scale by DeepMimic (its offsets are in these units).
URDF_SCALE = 0.25
#: Joint offsets from their parent in the urdf, at scale 1 (x forward, y up, z right).
_HIP_OFFSET = np.array([0.0, 0.0, 0.339548])
_THIGH = np.array([0.0, -1.686184, 0.0])
_SHANK = np.array([0.0, -1.63948, 0.0])
_FOOT_CENTRE = np.array([0.18, -0.09, 0.0])
_CHEST = np.array([0.0, 0.944604, 0.0])
_NECK = np.array([0.0, 0.895576, 0.0])
_SHOULDER = np.array([-0.0962, 0.974, 0.73244])
_UPPER_ARM = np.array([0.0, -1.099152, 0.0])
_FOREARM = np.array([0.0, -1.035788, 0.0])
#: Column of each side's hip quaternion, knee angle, ankle quaternion, shoulder quaternion and
#: elbow angle in a frame row.
_COLUMNS = {"Right": (16, 20, 21, 25, 29), "Left": (30, 34, 35, 39, 43)}
#: DeepMimic's y-up world to ours (z up): x stays, y becomes z, z becomes -y (a proper rotation).
_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class MocapClip:
    """Joint positions of a DeepMimic clip in our world frame (z up, metres).

    Attributes
    ----------
    name : str
        The clip's file name inside ``data/motions``.
    fps : float
    pelvis : (T, 3) float64
        Root (pelvis) position.
    hips, knees, ankles, feet, shoulders, elbows, wrists : (T, 2, 3) float64
        Joints of the legs and arms and the foot box centre, (left, right).
    chest, neck : (T, 3) float64
        Trunk joints (the neck joint is at the base of the head).
    root_rotations : (T, 3, 3) float64
        The pelvis link's world rotation; identity stands upright facing +x, its left +y.
    foot_rotations : (T, 2, 3, 3) float64
        The foot links' world rotations, (left, right); identity is a flat foot pointing at +x.
    """

    name: str
    fps: float
    pelvis: np.ndarray
    hips: np.ndarray
    knees: np.ndarray
    ankles: np.ndarray
    feet: np.ndarray
    shoulders: np.ndarray
    elbows: np.ndarray
    wrists: np.ndarray
    chest: np.ndarray
    neck: np.ndarray
    root_rotations: np.ndarray
    foot_rotations: np.ndarray


def motions_dir() -> Path:
    """Return the wheel's ``pybullet_data/data/motions`` folder.

    Raises
    ------
    MotionError
        When ``pybullet`` is not installed (``pip install pybullet``, in the ``test`` extra).
    """
    try:
        import pybullet_data
    except ImportError as error:
        raise MotionError("the DeepMimic reference clips need the pybullet wheel: pip install 'pybullet==3.2.7' "
                          "(it is in the project's test extra)", where="mocap") from error
    return Path(pybullet_data.getDataPath()) / "data" / "motions"


def _rotate(quaternions, vector):
    return quat_rotate(quaternions, np.broadcast_to(vector, quaternions.shape[:-1] + (3,)))


def _hinge(angle):
    """Return quaternions (T, 4) of the urdf's revolute joints (about z) by ``angle`` (T,) radians."""
    zero = np.zeros_like(angle)
    return np.column_stack([np.cos(angle / 2), zero, zero, np.sin(angle / 2)])


def load_clip(name: str, loops: int = 1) -> MocapClip:
    """Return a clip's joint positions, its loop played ``loops`` times end to end.

    Parameters
    ----------
    name : str
        Path inside ``data/motions``, e.g. ``"humanoid3d_walk.txt"``.
    loops : int
        A looping clip's last frame repeats its first pose one cycle on; the cycle (all
        frames but the last) is tiled with the root carried forward by that offset.
    """
    path = motions_dir() / name
    if not path.is_file():
        raise MotionError(f"no DeepMimic clip {name!r} in {path.parent}", where=str(path))
    frames = np.asarray(json.loads(path.read_text())["Frames"], dtype=np.float64)
    if frames.ndim != 2 or frames.shape[1] != 44:
        raise MotionError(f"{path}: expected 44 numbers a frame, got {frames.shape}", where=str(path))
    fps = 1.0 / float(np.median(frames[:, 0]))
    if loops > 1:
        cycle, shift = frames[:-1], frames[-1, 1:4] - frames[0, 1:4]
        shift[1] = 0.0
        tiled = np.concatenate([cycle] * loops + [frames[-1:]])
        tiled[:, 1:4] += np.repeat(np.arange(loops + 1), len(cycle))[:len(tiled), None] * shift
        tiled[-1, 1:4] = frames[-1, 1:4] + (loops - 1) * shift
        frames = tiled
    root = frames[:, 1:4]
    root_rotation = frames[:, 4:8]
    chest_rotation = quat_multiply(root_rotation, frames[:, 8:12])
    chest = root + _rotate(root_rotation, URDF_SCALE * _CHEST)
    neck = chest + _rotate(chest_rotation, URDF_SCALE * _NECK)
    limbs = {key: [] for key in ("hips", "knees", "ankles", "feet", "shoulders", "elbows", "wrists")}
    foot_rotations = []
    for side in ("Left", "Right"):
        hip_col, knee_col, ankle_col, shoulder_col, elbow_col = _COLUMNS[side]
        lateral = np.array([1.0, 1.0, 1.0 if side == "Right" else -1.0])
        hip = root + _rotate(root_rotation, URDF_SCALE * lateral * _HIP_OFFSET)
        thigh_rotation = quat_multiply(root_rotation, frames[:, hip_col:hip_col + 4])
        knee = hip + _rotate(thigh_rotation, URDF_SCALE * _THIGH)
        shank_rotation = quat_multiply(thigh_rotation, _hinge(frames[:, knee_col]))
        ankle = knee + _rotate(shank_rotation, URDF_SCALE * _SHANK)
        foot_rotation = quat_multiply(shank_rotation, frames[:, ankle_col:ankle_col + 4])
        foot_rotations.append(quat_to_matrix(foot_rotation))
        foot = ankle + _rotate(foot_rotation, URDF_SCALE * _FOOT_CENTRE)
        shoulder = chest + _rotate(chest_rotation, URDF_SCALE * lateral * _SHOULDER)
        arm_rotation = quat_multiply(chest_rotation, frames[:, shoulder_col:shoulder_col + 4])
        elbow = shoulder + _rotate(arm_rotation, URDF_SCALE * _UPPER_ARM)
        wrist = elbow + _rotate(quat_multiply(arm_rotation, _hinge(frames[:, elbow_col])), URDF_SCALE * _FOREARM)
        for key, value in zip(limbs, (hip, knee, ankle, foot, shoulder, elbow, wrist)):
            limbs[key].append(value)
    z_up = {key: np.stack(value, axis=1) @ _TO_Z_UP.T for key, value in limbs.items()}
    # a rotation R in DeepMimic's y-up world is M R M^T in ours
    feet = _TO_Z_UP @ np.stack(foot_rotations, axis=1) @ _TO_Z_UP.T
    pelvis_rotation = _TO_Z_UP @ quat_to_matrix(root_rotation) @ _TO_Z_UP.T
    return MocapClip(name, fps, root @ _TO_Z_UP.T, chest=chest @ _TO_Z_UP.T, neck=neck @ _TO_Z_UP.T,
                     root_rotations=pelvis_rotation, foot_rotations=feet, **z_up)
