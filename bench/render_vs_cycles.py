"""Our renderer beside Blender Cycles on the composed demo stage, one run (issue 16, goals 1 and 2).

Both sides render the same 8-frame chunk (the farm's unit; default frames 40-47) of the same
composed stage, camera (the wide master) and resolution (320x180) on the same threads (2), each
as one whole command timed from here: ``crafter-stage render`` at the preview preset, and a
Blender process (PyPI ``bpy``, its own venv, :mod:`pipeline.exchange.blender`) that imports the
USD stage and renders the frames with Cycles CPU at 16 spp + Open Image Denoise, max bounces 6.

Printed: the machine's load; per frame, the median of the chunk's steady-state frames (all but
the first, which pays start-up) for the render alone and the whole frame, ours / Cycles; the
whole chunk commands and their ratio; each side's first frame against a reference of its own
renderer (undenoised, at the samples the bound was measured with, else 1024; cached under
``renders/bench-cache/``) by SSIM and FLIP on the display image, and mean absolute error.
Exits 1 when the per-frame or chunk ratio is above 0.4, when our error is above today's
preview error (``bench/render_vs_cycles.bound.json``, ``--record-bound`` writes it) or above
Cycles'.

Blender's USD import drops the UsdLux DomeLight; the Cycles scene gets it back as a world
texture in the pipeline's orientation, so both render the same lights.

Run: ``.venv/bin/python bench/render_vs_cycles.py [--reference-spp N] [--first 40]``
(a first run renders both references at low CPU priority: at 1024 spp more than an hour on 2
loaded cores, 256 spp about 10 minutes; the output says which was used).
"""
from __future__ import annotations

import argparse
import fcntl
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.image_error import compare  # noqa: E402
from bench.scenarios.goals import finish  # noqa: E402
from pipeline.cli import main as cli  # noqa: E402
from pipeline.exchange.blender import BLENDER_REQUIREMENT, run_job  # noqa: E402

CYCLES_JOB = Path(__file__).with_name("cycles_job.py")
BOUND_FILE = Path(__file__).with_name("render_vs_cycles.bound.json")
CACHE = ROOT / "renders" / "bench-cache" / "render_vs_cycles"
RATIO_GOAL = 0.4
REFERENCE_PASS_SPP = 64


def machine_load() -> str:
    """Return the machine's ``uptime`` line (load averages over 1, 5, 15 min) and its cores."""
    uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    return f"{uptime}; {os.cpu_count()} cores"


def lowest_priority() -> None:
    """Put every thread of this process, and so what it starts next, at nice 19: the references are
    long, untimed work on a shared machine (they render after the timings)."""
    tasks = Path("/proc/self/task")
    for thread in [int(t.name) for t in tasks.iterdir()] if tasks.is_dir() else [0]:
        os.setpriority(os.PRIO_PROCESS, thread, 19)


def _digest(record: dict) -> str:
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()[:20]


def camera_request(stage, camera: str, first: int) -> dict:
    """Return the camera our chunk renders, as the Cycles job takes it (``{"to_world", "fov_x_deg", "clip"}``).

    The chunk's scene frames the wide master once, at its first frame; a USD camera is taken at
    that frame too (the Cycles job holds it still: the bench compares still cameras).
    """
    from pxr import Usd

    from pipeline.render.sensor import camera_at

    view = camera_at(stage, Usd.TimeCode(first), camera)
    return {"to_world": view.to_world.tolist(), "fov_x_deg": float(view.fov_x_deg),
            "clip": [float(c) for c in view.clip]}


def dome_request(stage, first: int) -> dict | None:
    """Return the stage's dome light for the Cycles job (``{"texture", "radiance", "to_world"}``), or None.

    ``to_world`` is the light-to-world rotation of the Mitsuba emitter the pipeline makes of it
    (pole turned onto the stage's up axis), read from :func:`pipeline.render.lights.light_emitters`.
    """
    from pxr import Sdf, Usd, UsdLux

    from pipeline.errors import RenderError
    from pipeline.render.lights import light_emitters, light_radiance
    from pipeline.render.variant import mitsuba

    domes = [prim for prim in stage.Traverse()
             if prim.IsA(UsdLux.DomeLight) or prim.GetTypeName() == "DomeLight_1"]
    if not domes:
        return None
    if len(domes) > 1:
        raise RenderError(f"{len(domes)} dome lights; the Cycles side takes one world, so the bench "
                          "needs a stage with at most one", where=", ".join(str(p.GetPath()) for p in domes))
    emitters = [e for e in light_emitters(stage, Usd.TimeCode(first), mitsuba()).values()
                if e["type"] in ("envmap", "constant")]
    texture = domes[0].GetAttribute("inputs:texture:file").Get()
    to_world = np.eye(4) if "to_world" not in emitters[0] else np.array(emitters[0]["to_world"].matrix,
                                                                         dtype=np.float64)
    return {"texture": texture.resolvedPath if isinstance(texture, Sdf.AssetPath) and texture.path else None,
            "radiance": [float(v) for v in light_radiance(domes[0])], "to_world": to_world.tolist()}


def run_ours(shot: Path, frames: range, res: tuple[int, int], camera: str, threads: int,
             out_dir: Path) -> tuple[float, dict]:
    """Run ``crafter-stage render`` on ``frames`` at the preview preset; return (wall s, its summary)."""
    command = [str(Path(sys.executable).with_name("crafter-stage")), "render", str(shot), "--preset", "preview",
               "--res", f"{res[0]}x{res[1]}", "--frames", f"{frames[0]}-{frames[-1]}", "--camera", camera,
               "--threads", str(threads), "--no-movie", "--out", str(out_dir), "--json"]
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall_s = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"crafter-stage render failed (exit {done.returncode}):\n{done.stderr[-2000:]}")
    return wall_s, json.loads(done.stdout)


def cycles_request(shot: Path, frames: range, res, spp: int, denoise: bool, bounces: int, threads: int,
                   camera: dict, dome: dict | None, out_dir: Path) -> dict:
    """Return the Cycles job's request (see ``bench/cycles_job.py``)."""
    return {"job": "cycles", "usd": str(shot.resolve()), "out_dir": str(out_dir), "first": frames[0],
            "last": frames[-1], "resolution": list(res), "spp": spp, "denoise": denoise,
            "max_bounces": bounces, "threads": threads, "camera": camera, "dome": dome}


def run_cycles(request: dict) -> tuple[float, dict]:
    """Run the Cycles job as one Blender process; return (wall s, its result)."""
    started = time.perf_counter()
    result = run_job(request, script=CYCLES_JOB)
    return time.perf_counter() - started, result


def cached(path: Path, what: str, render: Callable[[Path], None]) -> Path:
    """Return ``path``, calling ``render(path)`` first when it is missing.

    Under an exclusive lock (``path`` with ``.lock``), so two benches sharing the cache render a
    reference once: the second waits for it.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not path.is_file():
            print(f"rendering {what} (cached as {path}) ...", flush=True)
            started = time.perf_counter()
            render(path)
            print(f"  {time.perf_counter() - started:.0f} s", flush=True)
    return path


def our_reference(shot: Path, stage, frame: int, first: int, res, camera: str, spp: int, threads: int,
                  cache: Path) -> Path:
    """Return the cached EXR of our renderer's reference for ``frame``, rendering it when missing.

    The full-quality ``path`` integrator (StageScene's default depth) with the preview's box
    filter, ``spp`` samples as passes of 64 with their own seeds, averaged, no denoising. The
    key holds the stage, frame, camera, size, samples and Mitsuba's version, not our render
    code: the reference stays what the renderer converged to when it was made, so a speed-up
    that changes the converged image (shorter paths, clamping) shows up as error. Delete the
    cache to take a deliberate change of the converged image.
    """
    from importlib.metadata import version

    from pipeline.render.image import write_exr
    from pipeline.render.job import stage_hash
    from pipeline.render.translate import StageScene
    from pipeline.render.variant import set_render_threads

    key = _digest({"renderer": "mitsuba", "mitsuba": version("mitsuba"), "stage": stage_hash(shot), "frame": frame,
                   "framed_at": first, "camera": camera, "res": list(res), "spp": spp})

    def render(path: Path) -> None:
        set_render_threads(threads)
        scene = StageScene(stage, first, res, camera=camera, aovs=True)
        scene.set_time(frame)
        passes = max(1, spp // REFERENCE_PASS_SPP)
        total = np.zeros((res[1], res[0], 3), dtype=np.float64)
        for index in range(passes):
            total += scene.render(spp // passes, seed=100_000 + index)[..., :3]
        write_exr(path, (total / passes).astype(np.float32),
                  {"renderer": "mitsuba", "frame": frame, "spp": passes * (spp // passes), "key": key})

    return cached(cache / f"ours.{frame:04d}.{spp}spp.{key}.exr", f"our {spp}-spp reference of frame {frame}",
                  render)


def cycles_reference(shot: Path, stage, frame: int, request: dict, spp: int, cache: Path) -> Path:
    """Return the cached EXR of Cycles' reference for ``frame`` (``spp`` samples, no denoising)."""
    from pipeline.render.job import stage_hash

    reference = {**request, "first": frame, "last": frame, "spp": spp, "denoise": False}
    key = _digest({"renderer": "cycles", "bpy": BLENDER_REQUIREMENT, "stage": stage_hash(shot),
                   "job": hashlib.sha256(CYCLES_JOB.read_bytes()).hexdigest(),
                   **{k: v for k, v in reference.items() if k not in ("out_dir", "usd", "threads")}})

    def render(path: Path) -> None:
        with tempfile.TemporaryDirectory(prefix="cycles-reference-") as folder:
            shutil.move(run_cycles({**reference, "out_dir": folder})[1]["frames"][0]["exr"], path)

    return cached(cache / f"cycles.{frame:04d}.{spp}spp.{key}.exr",
                  f"Cycles' {spp}-spp reference of frame {frame}", render)


def reference_paths(args, stage, frame: int, res: tuple[int, int], request: dict) -> dict[str, Path]:
    """Return ``{"ours", "cycles"}`` -> the cached reference EXRs of ``frame`` (the chunk's first)."""
    return {"ours": our_reference(args.shot, stage, frame, frame, res, args.camera, args.reference_spp,
                                  args.threads, args.cache),
            "cycles": cycles_reference(args.shot, stage, frame, request, args.reference_spp, args.cache)}


def steady(frames: list[dict], key: str) -> float:
    """Return the median of ``key`` over all frames but the first (which pays start-up)."""
    return statistics.median(f[key] for f in frames[1:])


def print_times(args, frames: range, loads: list[tuple[str, str]], ours: dict, cycles: dict) -> dict:
    """Print the load and both sides' times; return ``{"per_frame": (ours, Cycles) s, "chunk": ratio}``."""
    per_frame = {"render": (steady(ours["frame_timings"], "render_s") + steady(ours["frame_timings"], "denoise_s"),
                            steady(cycles["frames"], "render_s")),
                 "whole frame": (steady(ours["frame_timings"], "seconds"), steady(cycles["frames"], "seconds"))}
    print(f"\n{args.shot.name} frames {frames[0]}-{frames[-1]}, {args.camera}, {args.res}, "
          f"{args.threads} threads; "
          f"ours: preview preset ({ours['settings'].split(' code=')[0]}); Cycles ({cycles['blender']}): "
          f"CPU {args.cycles_spp} spp + OIDN, max bounces {args.max_bounces}")
    for label, load in loads:
        print(f"load {label:<13}{load}")
    heading = f"per frame (median of frames {frames[1]}-{frames[-1]})"
    print(f"\n{heading:<44}{'ours s':>9}{'Cycles s':>10}{'ratio':>8}")
    for label, (mine, theirs) in per_frame.items():
        detail = " (path tracing + denoise)" if label == "render" else ""
        print(f"{label + detail:<44}{mine:>9.2f}{theirs:>10.2f}{mine / theirs:>8.2f}")
    print(f"{f'first frame {frames[0]} (start-up included)':<44}{ours['frame_timings'][0]['seconds']:>9.2f}"
          f"{cycles['frames'][0]['seconds'] + cycles['import_s']:>10.2f}")
    chunk_ratio = ours["wall_s"] / cycles["wall_s"]
    print(f"{f'whole command, {len(frames)} frames (from the shell)':<44}{ours['wall_s']:>9.2f}"
          f"{cycles['wall_s']:>10.2f}{chunk_ratio:>8.2f}", flush=True)
    return {"per_frame": per_frame["whole frame"], "chunk": chunk_ratio}


def print_errors(args, frame: int, errors: dict) -> list[str]:
    """Print both sides' errors against their references; return the metric names printed."""
    metrics = ["ssim_error", "mae"] + (["flip"] if args.flip else [])
    print(f"\nerror of frame {frame} vs its renderer's own {args.reference_spp}-spp reference "
          f"(undenoised; cache {args.cache}), on the display image:")
    print(f"{'':<10}" + "".join(f"{m:>12}" for m in metrics))
    for side, values in errors.items():
        print(f"{side:<10}" + "".join(f"{values[m]:>12.4f}" for m in metrics))
    print(f"images: {args.out}")
    return metrics


def read_bound(args, errors: dict, metrics: list[str], frame: int, load: str, stage: str) -> dict:
    """Return the recorded bound on our error, first recording this run's when ``--record-bound``.

    ``stage`` is the stage hash of this run's shot; a bound measured on another build (or
    against references of other samples) is used, with a note saying so.
    """
    if args.record_bound:
        BOUND_FILE.write_text(json.dumps({
            "measured": args.record_bound, "stage": stage, "reference_spp": args.reference_spp, "frame": frame,
            "camera": args.camera, "res": args.res, "errors": {m: errors["ours"][m] for m in metrics},
            "load": load, "command": " ".join(sys.argv[1:])}, indent=2) + "\n")
        print(f"recorded our error as the bound in {BOUND_FILE.relative_to(ROOT)}")
    if not BOUND_FILE.is_file():
        raise SystemExit(f"{BOUND_FILE}: no recorded bound; measure it at the commit it stands for "
                         "with --record-bound 'commit <sha> ...'")
    bound = json.loads(BOUND_FILE.read_text())
    if bound["reference_spp"] != args.reference_spp:
        print(f"note: the bound was measured against a {bound['reference_spp']}-spp reference, this run's "
              f"is {args.reference_spp} spp (a noisier reference raises both errors)")
    if bound.get("stage") != stage:
        print("note: the bound was measured on another build of the shot (stage hash differs)")
    print(f"bound (today's preview error; {bound['measured']}): "
          + ", ".join(f"{m} {v:.4f}" for m, v in bound["errors"].items()))
    return bound


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shot", type=Path, default=ROOT / "stages" / "demo" / "shot.usda")
    parser.add_argument("--first", type=int, default=40, help="first frame of the chunk (error: on this frame)")
    parser.add_argument("--frames", type=int, default=8, help="chunk length (default 8, the farm's)")
    parser.add_argument("--res", default="320x180")
    parser.add_argument("--camera", default="wide_master")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--cycles-spp", type=int, default=16)
    parser.add_argument("--max-bounces", type=int, default=6)
    parser.add_argument("--reference-spp", type=int,
                        help="samples of both references (default: the bound's, else 1024; fewer for a "
                             "quick look)")
    parser.add_argument("--cache", type=Path, default=CACHE, help=f"reference cache (default {CACHE})")
    parser.add_argument("--cycles-first", action="store_true",
                        help="run Cycles' chunk before ours (the load drifts: swap the order to see its share)")
    parser.add_argument("--as-is", action="store_true",
                        help="render the shot as it is, without `crafter-stage build` first (a frozen copy)")
    parser.add_argument("--references-only", action="store_true",
                        help="only render (or find) both references, at the lowest CPU priority")
    parser.add_argument("--no-flip", dest="flip", action="store_false", help="skip FLIP (needs the [bench] extra)")
    parser.add_argument("--out", type=Path, default=ROOT / "renders" / "bench" / "render_vs_cycles",
                        help="where the compared images are written")
    parser.add_argument("--record-bound", metavar="HOW",
                        help="write our error as today's bound to bench/render_vs_cycles.bound.json, "
                             "HOW saying where it was measured (e.g. 'commit f55d1cc')")
    args = parser.parse_args()
    from pipeline.render.image import display_image, read_exr, write_png
    from pipeline.render.job import stage_hash
    from pipeline.usdio.open import open_stage

    if args.reference_spp is None:
        args.reference_spp = json.loads(BOUND_FILE.read_text())["reference_spp"] if BOUND_FILE.is_file() else 1024
    res = tuple(int(v) for v in args.res.split("x"))
    frames = range(args.first, args.first + args.frames)
    if not args.as_is and cli(["build", str(args.shot)]):
        raise SystemExit(f"could not build {args.shot}")
    stage = open_stage(args.shot)
    request = cycles_request(args.shot, frames, res, args.cycles_spp, True, args.max_bounces, args.threads,
                             camera_request(stage, args.camera, frames[0]), dome_request(stage, frames[0]), Path())
    if args.references_only:
        lowest_priority()
        for path in reference_paths(args, stage, frames[0], res, request).values():
            print(path)
        return 0
    loads = [("before", machine_load())]
    with tempfile.TemporaryDirectory(prefix="render-vs-cycles-") as folder:
        sides = {"ours": lambda: run_ours(args.shot, frames, res, args.camera, args.threads,
                                          Path(folder) / "ours"),
                 "Cycles": lambda: run_cycles({**request, "out_dir": str(Path(folder) / "cycles")})}
        runs = {}
        for side in (("Cycles", "ours") if args.cycles_first else ("ours", "Cycles")):
            wall_s, runs[side] = sides[side]()
            runs[side]["wall_s"] = wall_s
            loads.append((f"after {side}", machine_load()))
        ours, cycles = runs["ours"], runs["Cycles"]
        images = {"ours": read_exr(Path(ours["exr"][0]))[0],
                  "cycles": read_exr(Path(cycles["frames"][0]["exr"]))[0]}
    times = print_times(args, frames, loads, ours, cycles)
    lowest_priority()
    paths = reference_paths(args, stage, frames[0], res, request)
    references = {side: read_exr(path)[0] for side, path in paths.items()}
    errors = {side: compare(images[side], references[side], flip=args.flip) for side in images}
    args.out.mkdir(parents=True, exist_ok=True)
    for side in images:
        write_png(args.out / f"{side}.{frames[0]:04d}.png", display_image(images[side][..., :3]))
        write_png(args.out / f"{side}_reference.{frames[0]:04d}.png", display_image(references[side][..., :3]))
    metrics = print_errors(args, frames[0], errors)
    bound = read_bound(args, errors, metrics, frames[0], dict(loads)["after ours"], stage_hash(args.shot))
    goals = {"per_frame_ratio_le_0.4": times["per_frame"][0] <= RATIO_GOAL * times["per_frame"][1],
             "chunk_ratio_le_0.4": times["chunk"] <= RATIO_GOAL}
    # Mean absolute error is printed, not gated: it rewards blur (bench/image_error.py).
    for metric in ("ssim_error",) + (("flip",) if args.flip else ()):
        goals[f"{metric}_not_above_today"] = errors["ours"][metric] <= bound["errors"][metric]
        goals[f"{metric}_not_above_cycles"] = errors["ours"][metric] <= errors["cycles"][metric]
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
