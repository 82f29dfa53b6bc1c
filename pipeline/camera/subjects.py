"""The characters as the camera sees them: per-frame framing points, heads, feet and facing.

Read from the composed stage (every override layer applied), so the cameras follow the
animation that is rendered.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.body.kinematics import forward_kinematics, heading, joint_positions
from pipeline.body.skinning import skin
from pipeline.usdio.skel import read_animation

HEAD_MARKERS = ("LFHD", "RFHD", "LBHD", "RBHD")


@dataclass(frozen=True)
class Subject:
    """One character on the frame grid ``0..T-1``.

    Attributes
    ----------
    name : str
    points : (T, P, 3) float64
        Framing points, metres: the 67 markers plus the top of the head.
    head : (T, 3) float64
        Head centre (mean of the four head markers), metres.
    pelvis : (T, 3) float64
        Hips joint, metres.
    facing : (T, 2) float64
        Horizontal unit facing direction of the hips.
    """

    name: str
    points: np.ndarray
    head: np.ndarray
    pelvis: np.ndarray
    facing: np.ndarray


def frame_indices(times: np.ndarray, frames: int) -> np.ndarray:
    """Return, per frame ``0..frames-1``, the index of the sample held at it, (frames,) int.

    Parameters
    ----------
    times : (S,) float
        Sorted sample time codes (``[nan]`` for a rest pose only).
    frames : int
    """
    if np.isnan(times).all():
        return np.zeros(frames, dtype=np.int64)
    indices = np.searchsorted(times, np.arange(frames, dtype=np.float64), side="right") - 1
    return np.clip(indices, 0, len(times) - 1)


def read_subjects(stage, bodies: dict, min_frames: int = 1) -> dict[str, Subject]:
    """Return ``{character: Subject}`` from the composed ``/Shot/Cast/<Char>/Anim``.

    Parameters
    ----------
    stage : Usd.Stage
    bodies : dict of str to BodyModel
    min_frames : int
        Least length of the frame grid; it reaches every character's last sample, and a
        character's last pose is held past it.
    """
    animations = {name: read_animation(stage, name) for name in bodies}
    last = [times[-1] for _, _, times in animations.values() if not np.isnan(times).all()]
    frames = max([min_frames] + [int(t) + 1 for t in last])
    subjects = {}
    for name, body in bodies.items():
        rotations, root, times = animations[name]
        held = frame_indices(times, frames)
        world = forward_kinematics(body, rotations[held], root[held])
        markers = skin(body, world, "markers").astype(np.float64)
        top_vertex = int(np.argmax(body.rest_vertices[:, 2]))
        top = skin(body, world, np.array([top_vertex])).astype(np.float64)
        head_ids = [body.marker_names.index(marker) for marker in HEAD_MARKERS]
        subjects[name] = Subject(name=name, points=np.concatenate([markers, top], axis=1),
                                 head=markers[:, head_ids].mean(axis=1),
                                 pelvis=joint_positions(world)[:, body.joint_index("Hips")].copy(),
                                 facing=heading(body, world))
    return subjects
