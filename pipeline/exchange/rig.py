"""What every exporter shares: which characters and frames, joint names, units and up axis.

Our stage is Z-up, metres, characters facing -Y (DESIGN §7). Exchange formats mostly
expect Y-up: turning our space -90° about X maps -Y (the way a character faces) to +Z,
as mocap and game tools expect. The world pose of every joint is kept exactly; only
its coordinates change.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.body.quaternion import quat_to_matrix, rigid
from pipeline.cast.export import Z_UP_TO_Y_UP
from pipeline.cast.retarget import canonical_joint_name
from pipeline.errors import CrafterError
from pipeline.usdio.joints import CharacterAnimation, cast_names, read_character

#: Scene units of the exchange formats, in metres.
UNITS_M = {"m": 1.0, "cm": 0.01, "mm": 0.001}
#: Axis changes from our Z-up space, (3, 3) rotation matrices acting on column vectors.
UP_AXES = {"y": Z_UP_TO_Y_UP, "z": np.eye(3)}


class ExportError(CrafterError):
    """A shot, character, frame range or option cannot be exported as asked."""


@dataclass(frozen=True)
class ExportCharacter:
    """One character ready to export: its animation, the frames asked for, the names to write.

    Attributes
    ----------
    animation : CharacterAnimation
        As read from the composed stage (all frames).
    frame_indices : (F,) int
        Indices into ``animation.frames`` of the frames to export.
    names : tuple of str
        J joint names to write, in the skeleton's order.
    """

    animation: CharacterAnimation
    frame_indices: np.ndarray
    names: tuple

    @property
    def frames(self) -> np.ndarray:
        """Return the exported time codes, (F,) float64."""
        return self.animation.frames[self.frame_indices]

    def world_transforms(self) -> np.ndarray:
        """Return the exported frames' world joint transforms, (F, J, 4, 4) float64, metres, Z-up."""
        animation = self.animation
        rotations = quat_to_matrix(animation.local_rotations[self.frame_indices])
        translations = np.broadcast_to(animation.rest_local[:, :3, 3], rotations.shape[:2] + (3,)).copy()
        translations[:, 0] = animation.root_translation[self.frame_indices]
        local = rigid(rotations, translations)
        world = np.empty_like(local)
        world[:, 0] = animation.skeleton_to_world @ local[:, 0]
        for joint in range(1, len(animation.parents)):
            world[:, joint] = world[:, animation.parents[joint]] @ local[:, joint]
        return world

    def rest_world_transforms(self) -> np.ndarray:
        """Return the rest pose's world joint transforms, (J, 4, 4) float64, metres, Z-up."""
        animation = self.animation
        world = np.empty_like(animation.rest_local)
        world[0] = animation.skeleton_to_world @ animation.rest_local[0]
        for joint in range(1, len(animation.parents)):
            world[joint] = world[animation.parents[joint]] @ animation.rest_local[joint]
        return world


def export_names(animation: CharacterAnimation, name_map: dict[str, str] | None, where: str) -> tuple:
    """Return the joint names to write: mixamo names (``mixamorig:Hips``), or the user's map.

    Parameters
    ----------
    animation : CharacterAnimation
    name_map : dict, optional
        Our joint name -> theirs. Keys may be the original (``mixamorig:Hips``), the
        USD token (``mixamorig_Hips``) or the short name (``Hips``); unmapped joints keep
        their mixamo names.
    where : str
        What to name in errors (the map file).
    """
    names = list(animation.joint_names)
    if name_map:
        tokens = [path.rsplit("/", 1)[-1] for path in animation.joint_paths]
        keys = {}
        for index, (name, token) in enumerate(zip(names, tokens)):
            for key in (name, token, canonical_joint_name(name)):
                keys.setdefault(key, index)
        unknown = sorted(set(name_map) - set(keys))
        if unknown:
            raise ExportError(f"the joint map names joints the skeleton lacks: {', '.join(unknown[:5])}; "
                              f"keys are our names, e.g. {names[0]!r} or {canonical_joint_name(names[0])!r}", where)
        for key, theirs in name_map.items():
            if not isinstance(theirs, str) or not theirs or any(c.isspace() for c in theirs):
                raise ExportError(f"the joint map sends {key!r} to {theirs!r}; expected a name without spaces", where)
            names[keys[key]] = theirs
    doubled = sorted({name for name in names if names.count(name) > 1})
    if doubled:
        raise ExportError(f"the joint map gives several joints the name {doubled[0]!r}; names must be unique", where)
    return tuple(names)


def select_characters(stage, shot_path: str, character: str | None, frames: range | None,
                      name_map: dict[str, str] | None = None, map_path: str = "--map") -> list[ExportCharacter]:
    """Return the characters to export (all of the cast, or ``character``) with their frames.

    Parameters
    ----------
    stage : Usd.Stage
        The composed shot.
    shot_path : str
        The shot file, named in errors.
    character : str, optional
        One name under ``/Shot/Cast``; None exports the whole cast.
    frames : range, optional
        Time codes to export (inclusive range); None for every authored frame.
    """
    names = cast_names(stage)
    if not names:
        raise ExportError("the stage has no characters; build the shot first with `crafter-stage build SHOT`",
                          shot_path)
    if character is not None and character not in names:
        raise ExportError(f"no character {character!r}; the cast is {', '.join(names)} "
                          "(pass one with --character, or leave it out to export all)", shot_path)
    selected = []
    for name in [character] if character else names:
        animation = read_character(stage, name, shot_path)
        indices = np.arange(len(animation.frames))
        if frames is not None:
            indices = np.flatnonzero((animation.frames >= frames.start) & (animation.frames <= frames.stop - 1))
            if not len(indices):
                raise ExportError(f"--frames {frames.start}-{frames.stop - 1} holds none of {name}'s frames "
                                  f"({animation.frames[0]:g}-{animation.frames[-1]:g})", shot_path)
        selected.append(ExportCharacter(animation, indices, export_names(animation, name_map, map_path)))
    return selected
