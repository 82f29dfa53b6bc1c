"""Render ``stages/look/own_character.png``: the brought character acting in the demo shot.

``stages/look/shot.usda`` is the demo plot ("Jack sits on the sofa. Amy walks in from the door
and they hug.") with Jack brought as ``own_character.glb`` (``make_character.py``). Build it
first (``crafter-stage build stages/look/shot.usda``), then:

    python stages/look/own_character_sheet.py [--frames 8] [--res 320x180] [--spp 8]

Evenly spaced frames of the live camera and one where Jack sits, denoised, in one grid.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from pipeline.metrics.report import shot_metrics  # noqa: E402
from pipeline.metrics.stage import stage_motions  # noqa: E402
from pipeline.render.image import contact_sheet  # noqa: E402
from pipeline.render.job import render_frame  # noqa: E402
from pipeline.render.translate import StageScene  # noqa: E402
from pipeline.scene.load import load_scene_grid  # noqa: E402
from pipeline.usdio.open import open_stage  # noqa: E402
from pipeline.usdio.skel import read_bodies  # noqa: E402

HERE = Path(__file__).resolve().parent


def sheet_frames(stage, count: int) -> list[int]:
    """Return ``count`` evenly spaced frames of the shot's last three quarters (the first shows Amy at
    the door), one of them replaced by Jack's first seated frame."""
    start, end = int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode())
    frames = [int(f) for f in np.linspace(start + 0.25 * (end - start), end - 15, count).round()]
    bodies = read_bodies(stage)
    report = shot_metrics(stage_motions(stage, bodies), bodies, load_scene_grid(stage))
    seats = [seat["frame"] for seat in report["per_character"]["Jack"]["seats"]]
    if seats:
        nearest = int(np.argmin([abs(f - seats[0]) for f in frames]))
        frames[nearest] = int(seats[0]) + 10
    return sorted(frames)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--res", default="320x180")
    parser.add_argument("--spp", type=int, default=8)
    args = parser.parse_args()
    width, height = (int(v) for v in args.res.split("x"))
    stage = open_stage(HERE / "shot.usda")
    frames = sheet_frames(stage, args.frames)
    scene = StageScene(stage, frames[0], (width, height), aovs=True)
    images = [(frame, render_frame(scene, frame, args.spp, True).pixels) for frame in frames]
    from PIL import Image

    Image.fromarray(contact_sheet(images, columns=4, thumb_width=width)).save(HERE / "own_character.png")
    print(HERE / "own_character.png", frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
