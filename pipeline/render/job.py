"""Render a shot: composed stage -> EXR + PNG per frame, an MP4 and a contact sheet.

Layout under ``out_dir``: ``frames/<shot>.<frame:04d>.exr`` (linear, half float, metadata),
``frames/<shot>.<frame:04d>.png`` (display), ``<shot>.mp4``, ``<shot>.contact.png``.
Resumable: a frame whose EXR carries the same stage hash and render settings is skipped, and
the stage is translated only when some frame needs rendering. The settings include a digest
of the render code and the versions of the packages it runs (Mitsuba, OpenImageIO, ...), so
a changed renderer re-renders. Frames are written atomically.
"""
from __future__ import annotations

import hashlib
import json
import os
import time as clock
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from pipeline.errors import RenderError
from pipeline.provenance import code_record
from pipeline.render.denoise import denoise as oidn_denoise
from pipeline.render.denoise import split_channels
from pipeline.render.image import (DEFAULT_VIEW, contact_sheet, display_image, exr_metadata,
                                   write_exr, write_png)
from pipeline.render.translate import Deform, StageScene
from pipeline.render.variant import set_render_threads
from pipeline.render.video import write_mp4
from pipeline.usdio.atomic import dependencies_sha256
from pipeline.usdio.deform import SkinnedStage
from pipeline.usdio.open import open_stage

RENDERS_ENV = "CRAFTER_RENDERS"


@dataclass(frozen=True)
class Preset:
    """Render settings: ``resolution`` (width, height) px, samples per pixel, OIDN on/off."""

    resolution: tuple[int, int]
    spp: int
    denoise: bool


# preview: 320x180 so a whole shot previews in minutes (issue 16: ~1.6 s a frame on 2 cores);
# --res 480x270 gives the former preview size.
PRESETS = {"preview": Preset((320, 180), 16, True), "final": Preset((1920, 1080), 256, False)}


@dataclass(frozen=True)
class FrameEvent:
    """Progress after one frame: ``done`` of ``total`` frames, this frame's wall ``seconds``."""

    frame: int
    done: int
    total: int
    seconds: float
    skipped: bool


@dataclass(frozen=True)
class FrameImage:
    """One rendered frame.

    Attributes
    ----------
    color : (h, w, 3) float32
        Linear Rec.709 radiance (denoised when asked).
    pixels : (h, w, 3) uint8
        The display image (OCIO view).
    camera : str
        The camera it was seen through.
    timings : dict
        Seconds per phase: ``pose_s, render_s, denoise_s, display_s``.
    """

    color: np.ndarray
    pixels: np.ndarray
    camera: str
    timings: dict


def render_frame(scene: StageScene, frame: int, spp: int, denoise: bool,
                 view: str = DEFAULT_VIEW) -> FrameImage:
    """Pose ``scene`` at ``frame``, render it (seed = frame), denoise and display-transform it."""
    timings = {"pose_s": 0.0, "render_s": 0.0, "denoise_s": 0.0, "display_s": 0.0}
    phase = clock.perf_counter()
    posed = scene.set_time(frame)
    timings["pose_s"] = clock.perf_counter() - phase
    phase = clock.perf_counter()
    color, albedo, normal = split_channels(scene.render(spp, seed=frame))
    timings["render_s"] = clock.perf_counter() - phase
    if denoise:
        phase = clock.perf_counter()
        color = oidn_denoise(color, albedo, normal)
        timings["denoise_s"] = clock.perf_counter() - phase
    phase = clock.perf_counter()
    pixels = display_image(color, view)
    timings["display_s"] = clock.perf_counter() - phase
    return FrameImage(color, pixels, posed["camera"], timings)


def render_still(stage, frame: int, res: tuple[int, int] = PRESETS["preview"].resolution,
                 spp: int = PRESETS["preview"].spp, denoise: bool = True,
                 camera: str | None = None, view: str = DEFAULT_VIEW,
                 threads: int | None = None) -> tuple[np.ndarray, dict]:
    """Render one frame of an open stage (muted layers and all) and return its display image.

    Parameters
    ----------
    stage : Usd.Stage
        The composed shot as the caller has it (e.g. with layers muted for review).
    frame : int
        Time code.
    res, spp, denoise, camera, view, threads
        As for ``render_shot``.

    Returns
    -------
    pixels : (h, w, 3) uint8
        The display image.
    info : dict
        ``frame``, ``camera``, ``color`` ((h, w, 3) float32 linear radiance) and ``timings``
        (``translate_s`` and the phases of ``render_frame``, seconds).
    """
    if spp < 1 or min(res) < 2:
        raise RenderError(f"spp {spp} and resolution {res[0]}x{res[1]} must be >= 1 and >= 2x2",
                          where=stage.GetRootLayer().identifier)
    set_render_threads(threads)
    phase = clock.perf_counter()
    scene = StageScene(stage, frame, res, camera=camera, aovs=denoise)
    translate_s = clock.perf_counter() - phase
    image = render_frame(scene, frame, spp, denoise, view)
    return image.pixels, {"frame": int(frame), "camera": image.camera, "color": image.color,
                          "timings": {"translate_s": translate_s, **image.timings}}


def stage_hash(shot_path: Path) -> str:
    """Return the SHA-256 (hex) over every file the composed shot depends on
    (``usdio.atomic.dependencies_sha256`` of the root layer)."""
    return dependencies_sha256(shot_path)


def default_render_dir(shot_path: Path) -> Path:
    """Return the render root of DESIGN §7 (without ``--out``).

    ``$CRAFTER_RENDERS/<shot>``, else ``renders/<shot>/`` in the nearest ancestor of the shot
    that has a ``renders/`` folder, else ``renders/<shot>/`` beside the shot.
    """
    shot_path = Path(shot_path).resolve()
    if os.environ.get(RENDERS_ENV):
        return Path(os.environ[RENDERS_ENV]) / shot_path.stem
    for folder in shot_path.parents:
        if (folder / "renders").is_dir():
            return folder / "renders" / shot_path.stem
    return shot_path.parent / "renders" / shot_path.stem


def frame_paths(out_dir: Path, shot_name: str, frame: int) -> tuple[Path, Path]:
    """Return the (EXR, PNG) paths of one frame under ``out_dir/frames``."""
    folder = Path(out_dir) / "frames"
    return folder / f"{shot_name}.{frame:04d}.exr", folder / f"{shot_name}.{frame:04d}.png"


def _settings(resolution, spp, denoise, camera, view) -> str:
    code = hashlib.sha256(json.dumps(code_record(__name__), sort_keys=True).encode()).hexdigest()[:16]
    return f"{resolution[0]}x{resolution[1]} spp={spp} denoise={int(denoise)} " \
           f"camera={camera or 'live'} view={view} code={code}"


def render_shot(shot_path: Path, frames: range | None = None,
                res: tuple[int, int] = PRESETS["preview"].resolution, spp: int = 16,
                denoise: bool = True, camera: str | None = None,
                out_dir: Path | None = None, progress: Callable[[FrameEvent], None] | None = None,
                deform: Deform | None = None, movie: bool = True,
                view: str = DEFAULT_VIEW, threads: int | None = None) -> dict:
    """Render frames of a shot and return a summary.

    Parameters
    ----------
    shot_path : Path
        The shot's root layer (any USD stage with meshes works).
    frames : range, optional
        Frame numbers (= time codes); default: startTimeCode..endTimeCode inclusive.
    res : tuple of 2 int
        Width, height in pixels.
    spp : int
        Samples per pixel.
    denoise : bool
        Render albedo/normal AOVs and run OIDN on each frame.
    camera : str, optional
        Camera prim path or ``"wide_master"``; default: the live camera per frame.
    out_dir : Path, optional
        Render folder; default ``default_render_dir(shot_path)``.
    progress : callable, optional
        Called with a FrameEvent after every frame (rendered or skipped).
    deform : callable, optional
        ``deform(prim_path, time) -> (n, 3)`` world points of a deforming mesh, or None; default
        ``pipeline.usdio.deform.SkinnedStage`` (UsdSkel's skinning, one product per skeleton).
    movie : bool
        Also write the MP4 and contact sheet of these frames (a farm chunk passes False).
    view : str
        OCIO view for the PNGs (see ``image.display_image``).
    threads : int, optional
        Mitsuba render threads for this process; default all cores.

    Returns
    -------
    dict
        ``shot, out_dir, frames, rendered, skipped, exr, png, mp4, contact_sheet, stage_hash,
        settings, fps, seconds, seconds_per_frame, timings`` (summed per phase, seconds) and
        ``frame_timings``: per rendered frame ``{"frame", "seconds"}`` (wall) and its phases
        (the movie's writing is in ``timings`` only).
    """
    started = clock.perf_counter()
    shot_path = Path(shot_path)
    stage = open_stage(shot_path)
    if frames is None:
        frames = range(int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode()) + 1)
    if len(frames) == 0:
        raise RenderError("no frames to render; pass a non-empty range such as --frames 0-47",
                          where=str(shot_path))
    if spp < 1 or min(res) < 2:
        raise RenderError(f"spp {spp} and resolution {res[0]}x{res[1]} must be >= 1 and >= 2x2",
                          where=str(shot_path))
    out_dir = Path(out_dir) if out_dir is not None else default_render_dir(shot_path)
    name = shot_path.stem
    digest = stage_hash(shot_path)
    settings = _settings(res, spp, denoise, camera, view)
    fps = float(stage.GetFramesPerSecond() or stage.GetTimeCodesPerSecond() or 30.0)
    timings = {"translate_s": 0.0, "pose_s": 0.0, "render_s": 0.0, "denoise_s": 0.0,
               "display_s": 0.0, "write_s": 0.0}
    scene = None
    display_frames, rendered, skipped, frame_timings = [], [], [], []
    for done, frame in enumerate(frames, start=1):
        frame_started = clock.perf_counter()
        exr_path, png_path = frame_paths(out_dir, name, frame)
        metadata = exr_metadata(exr_path)
        if (metadata and metadata.get("stageHash") == digest
                and metadata.get("settings") == settings and png_path.is_file()):
            skipped.append(frame)
            if movie:
                display_frames.append((frame, _read_png(png_path)))
        else:
            before = dict(timings)
            if scene is None:
                set_render_threads(threads)
                phase = clock.perf_counter()
                scene = StageScene(stage, frame, res, camera=camera, aovs=denoise,
                                   deform=deform if deform is not None else SkinnedStage(stage))
                timings["translate_s"] += clock.perf_counter() - phase
            image = render_frame(scene, frame, spp, denoise, view)
            for key, seconds in image.timings.items():
                timings[key] += seconds
            color, pixels = image.color, image.pixels
            phase = clock.perf_counter()
            write_png(png_path, pixels)
            # The EXR goes last: its presence with a matching hash is what marks a frame done.
            write_exr(exr_path, color, {"shot": name, "frame": int(frame), "camera": image.camera,
                                        "spp": int(spp), "stageHash": digest,
                                        "settings": settings, "denoised": int(denoise)})
            timings["write_s"] += clock.perf_counter() - phase
            rendered.append(frame)
            frame_timings.append({"frame": int(frame), "seconds": clock.perf_counter() - frame_started,
                                  **{key: timings[key] - before[key] for key in timings}})
            if movie:
                display_frames.append((frame, pixels))
        if progress is not None:
            progress(FrameEvent(frame, done, len(frames), clock.perf_counter() - frame_started,
                                frame in skipped))
    mp4_path = sheet_path = None
    if movie:
        phase = clock.perf_counter()
        mp4_path = write_mp4(out_dir / f"{name}.mp4", [p for _, p in display_frames], fps)
        sheet_path = write_png(out_dir / f"{name}.contact.png", contact_sheet(
            display_frames[:: max(1, len(display_frames) // 24)]))
        timings["write_s"] += clock.perf_counter() - phase
    seconds = clock.perf_counter() - started
    return {"shot": str(shot_path), "out_dir": str(out_dir), "frames": [frames[0], frames[-1]],
            "rendered": rendered, "skipped": skipped,
            "exr": [str(frame_paths(out_dir, name, f)[0]) for f in frames],
            "png": [str(frame_paths(out_dir, name, f)[1]) for f in frames],
            "mp4": str(mp4_path) if mp4_path else None,
            "contact_sheet": str(sheet_path) if sheet_path else None,
            "stage_hash": digest, "settings": settings, "fps": fps, "seconds": seconds,
            "seconds_per_frame": seconds / len(frames), "timings": timings,
            "frame_timings": frame_timings}


def _read_png(path: Path) -> np.ndarray:
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))
