"""Convert a rigged character between FBX and GLB with Blender's own importers and exporters.

Run by a Python that has ``bpy`` (``.venv-blender``, see ``pipeline.exchange.blender``):

    python blender_convert.py fbx_to_glb character.fbx character.glb
    python blender_convert.py glb_to_fbx character.glb character.fbx

:func:`convert` runs it from the pipeline's Python. FBX is read for the cast this way
(``pipeline.cast.rigged_asset.read_fbx_asset``); the other direction makes FBX test assets.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

MODES = ("fbx_to_glb", "glb_to_fbx")


def convert(mode: str, source: Path, target: Path, timeout_s: float = 600.0) -> Path:
    """Run Blender on ``source`` and return ``target``; raise RuntimeError with Blender's last lines."""
    from pipeline.exchange.blender import blender_python

    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, not {mode!r}")
    completed = subprocess.run([blender_python(), str(Path(__file__).resolve()), mode, str(source), str(target)],
                               capture_output=True, text=True, timeout=timeout_s)
    if completed.returncode != 0 or not Path(target).is_file():
        tail = (completed.stderr or completed.stdout).strip().splitlines()[-3:]
        raise RuntimeError(" / ".join(tail) or f"Blender exited {completed.returncode}")
    return Path(target)


def _run(mode: str, source: str, target: str) -> None:
    """Inside Blender: import ``source`` into an empty scene and export ``target``."""
    import bpy

    bpy.ops.wm.read_factory_settings(use_empty=True)
    if mode == "fbx_to_glb":
        bpy.ops.import_scene.fbx(filepath=source)
        bpy.ops.export_scene.gltf(filepath=target, export_format="GLB", export_skins=True, export_animations=False,
                                  export_morph=False, export_yup=True)
    else:
        bpy.ops.import_scene.gltf(filepath=source)
        bpy.ops.export_scene.fbx(filepath=target, add_leaf_bones=False, bake_anim=False, use_armature_deform_only=True,
                                 path_mode="COPY")


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] not in MODES:
        sys.exit(f"usage: blender_convert.py {{{'|'.join(MODES)}}} SOURCE TARGET")
    _run(*sys.argv[1:])
