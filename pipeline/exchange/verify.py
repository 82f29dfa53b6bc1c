"""Round trips: re-import an export with real third-party readers and measure its joints.

The reference is what a viewer of the shot sees: UsdSkel's world joint positions on the
composed stage (:func:`pipeline.usdio.joints.joint_world_positions`). Each reader's
joints are brought back to our space (Z-up, metres) with the export's stated unit and axis
conversion, matched by the exported names, and compared at every ``every``-th exported
frame. Readers:

- ``bvhio`` (PyPI, a maintained BVH reader and writer) and ``blender`` (Blender's BVH
  importer) for BVH;
- ``blender`` (Blender's FBX and glTF importers) for FBX and GLB, which also reports the
  bones' parents, so the hierarchy and names are checked too;
- ``pxr`` (usd-core) for USDZ.
"""
from __future__ import annotations

import numpy as np

from pipeline.exchange.rig import UNITS_M, UP_AXES, ExportCharacter, ExportError, select_characters
from pipeline.usdio.joints import joint_world_positions, read_character
from pipeline.usdio.open import open_stage

READERS = {"bvh": ("bvhio", "blender"), "fbx": ("blender",), "glb": ("blender",), "usdz": ("pxr",)}
#: The acceptance bound of a round trip, metres.
TOLERANCE_M = 1e-3


def _expected_parents(character: ExportCharacter) -> dict:
    parents = character.animation.parents
    return {name: (character.names[parent] if parent >= 0 else None) for name, parent in zip(character.names, parents)}


def _bvhio_positions(path: str, character: ExportCharacter, frame_indices, units: str, up: str) -> tuple:
    try:
        import bvhio
    except ImportError:
        raise ExportError("checking BVH needs the bvhio reader: pip install -e '.[test]'", "bvhio") from None
    root = bvhio.readAsHierarchy(path)
    layout = [joint for joint, _, _ in root.layout()]
    index = {name: k for k, name in enumerate(character.names)}
    parents = {joint.Name: (joint.Parent.Name if joint.Parent is not None else None) for joint in layout}
    positions = np.zeros((len(frame_indices), len(character.names), 3))
    for row, frame in enumerate(frame_indices):
        root.loadPose(int(frame))
        for joint in layout:
            positions[row, index[joint.Name]] = np.array(joint.PositionWorld, dtype=np.float64)
    return positions * UNITS_M[units] @ UP_AXES[up], parents


def _blender_positions(path: str, format: str, characters: list[ExportCharacter], frames, fps: float,
                       units: str | None, up: str | None) -> dict:
    from pipeline.exchange.blender import run_job

    request = {"job": "joints", "path": path, "format": format, "fps": fps, "frames": [int(f) for f in frames]}
    if format == "bvh":
        request.update(first=int(characters[0].frames[0]), bvh_scale=UNITS_M[units], up=up)
    armatures = run_job(request)["armatures"]
    out = {}
    for character in characters:
        name = character.animation.name
        armature = armatures.get(name) or (next(iter(armatures.values())) if len(armatures) == 1 else None)
        if armature is None:
            raise ExportError(f"Blender found no armature {name!r} (it found {', '.join(armatures) or 'none'})", path)
        missing = [joint for joint in character.names if joint not in armature["heads"]]
        if missing:
            raise ExportError(f"Blender's import lacks the joints {', '.join(missing[:5])}", path)
        positions = np.array([armature["heads"][joint] for joint in character.names], dtype=np.float64)
        out[name] = (np.swapaxes(positions, 0, 1), {joint: armature["parents"][joint] for joint in character.names})
    return out


def roundtrip(result: dict, name_map: dict | None = None, every: int = 10) -> dict:
    """Return each reader's joint errors against the composed shot for an export's files.

    Parameters
    ----------
    result : dict
        What :func:`pipeline.exchange.export.export_shot` returned (it must include
        ``shot``, the shot path).
    name_map : dict, optional
        The joint map the export used.
    every : int
        Compare every ``every``-th exported frame (the first and the last included).

    Returns
    -------
    dict
        ``{reader: {"max_error_m", "characters": {name: max error m}, "hierarchy_ok",
        "frames": compared time codes}}`` plus ``"ok"``: every error ≤ ``TOLERANCE_M`` and
        every hierarchy as exported.
    """
    shot = result["shot"]
    stage = open_stage(shot)
    first, last = result["frames"]
    selected = [select_characters(stage, shot, name, range(int(first), int(last) + 1), name_map)[0]
                for name in result["characters"]]
    format = result["format"]
    report = {}
    for reader in READERS[format]:
        errors, hierarchy_ok = {}, True
        compared = []
        blender = None
        if reader == "blender" and format != "bvh":
            indices = np.unique(np.r_[np.arange(0, len(selected[0].frames), every), len(selected[0].frames) - 1])
            blender = _blender_positions(result["files"][0], format, selected, selected[0].frames[indices],
                                         result["fps"], None, None)
        for number, character in enumerate(selected):
            indices = np.unique(np.r_[np.arange(0, len(character.frames), every), len(character.frames) - 1])
            frames = character.frames[indices]
            reference = joint_world_positions(stage, character.animation.name, frames, shot)
            if reader == "bvhio":
                positions, parents = _bvhio_positions(result["files"][number], character, indices,
                                                      result["units"], result["up"])
            elif reader == "blender" and format == "bvh":
                imported = _blender_positions(result["files"][number], "bvh", [character], frames,
                                              result["fps"], result["units"], result["up"])
                positions, parents = imported[character.animation.name]
            elif reader == "blender":
                positions, parents = blender[character.animation.name]
            else:
                package = open_stage(result["files"][0])
                positions = joint_world_positions(package, character.animation.name, frames, result["files"][0])
                # USDZ keeps the shot's own skeleton: its joint paths are its hierarchy.
                packaged = read_character(package, character.animation.name, result["files"][0])
                parents = (_expected_parents(character) if packaged.joint_paths == character.animation.joint_paths
                           else None)
            errors[character.animation.name] = float(np.abs(positions - reference).max())
            hierarchy_ok &= parents == _expected_parents(character)
            compared = [float(f) for f in frames]
        report[reader] = {"max_error_m": max(errors.values()), "characters": errors, "hierarchy_ok": hierarchy_ok,
                          "frames": compared}
    report["ok"] = all(r["max_error_m"] <= TOLERANCE_M and r["hierarchy_ok"] for r in report.values())
    return report
