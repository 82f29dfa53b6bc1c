"""Render speed on `make demo`'s shot (issue 16 goals 2-5): the baseline code beside today's, one run.

Default run, both sides as whole ``crafter-stage render`` commands (process start to exit, movie
and contact sheet included) on the same stage, frames, camera (wide master), size (320x180),
samples (16 + OIDN) and threads (2), interleaved so both see the same machine load:

1. the time split per frame (translate, pose, render, denoise, display, write; steady state =
   the chunk's frames after the first), wall and CPU seconds of a 4- and an 8-frame command;
2. the error of the chunk's first frame against a 1024-spp reference of our renderer (the cache
   ``bench/render_vs_cycles.py`` keeps, so both benches judge the same reference): SSIM error and
   mean absolute error of the display image (``bench.image_error``);
3. flicker: the mean frame-to-frame change of the display image on static pixels
   (``pipeline.render.stability``; masks from a same-seed AOV pass of today's code).

``--look-only SHOT [--own SHOT]`` times the cost of the sitcom look instead (issue 17): mi.render
+ OIDN per frame of the shot as it was before its look (lights layer muted, garments, hair and
eyes deactivated) and as it is, interleaved; with ``--own``, the default cast against a brought
character; goal: <= 25 % more.

``--whole-shot`` renders the whole shot at the preview preset (live camera, one process,
``--threads``): frames per minute, the split, and the goal of <= 20 minutes; ``--frames N``
times the first N frames instead and extrapolates (said so in the output).

Exits 1 when today's error or flicker is above the baseline's (within ``--tolerance``), or the
whole shot misses 20 minutes. The baseline is the code of a commit (``--baseline``, default
f55d1cc, the session's start), unpacked with ``git archive`` and run with its own PYTHONPATH.

Run: ``.venv/bin/python bench/render.py [--as-is] [--shot S]`` (about 10 minutes on 2 idle cores,
an hour for the reference the first time); ``.venv/bin/python bench/render.py --whole-shot``
(about 20 minutes).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.image_error import compare  # noqa: E402
from bench.render_vs_cycles import CACHE, machine_load, our_reference  # noqa: E402
from bench.scenarios.goals import finish  # noqa: E402
from pipeline.cli import main as cli  # noqa: E402

BASELINE = "f55d1cc"
WHOLE_SHOT_GOAL_S = 20 * 60.0
PHASES = ("translate_s", "pose_s", "render_s", "denoise_s", "display_s", "write_s")


def baseline_tree(commit: str, folder: Path) -> Path:
    """Unpack ``pipeline/`` and ``schemas/`` of ``commit`` into ``folder`` and return it (a code root)."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "pipeline", "schemas"],
                             capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    return folder


def run_cli(code: Path, command: list[str]) -> dict:
    """Run ``crafter-stage COMMAND --json`` with the code under ``code`` (its working folder, so
    its ``pipeline`` is the one imported); return the printed JSON.

    The result gains ``wall_s`` (the whole command, from here), ``cpu_s`` (user + system CPU
    seconds of it and its workers, all threads) and ``load`` (``uptime`` before it).
    """
    load = machine_load()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "pipeline.cli", *command, "--json"], capture_output=True,
                          text=True, cwd=code, env={**os.environ, "PYTHONPATH": str(code)})
    wall_s = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"crafter-stage {command[0]} ({code}) failed, exit {done.returncode}:\n{done.stderr[-2000:]}")
    result = json.loads(done.stdout)
    result.update(wall_s=wall_s, load=load,
                  cpu_s=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return result


def run_render(code: Path, shot: Path, out_dir: Path, options: list[str]) -> dict:
    """Return ``run_cli`` of ``crafter-stage render SHOT --out OUT OPTIONS`` (the render summary)."""
    return run_cli(code, ["render", str(shot.resolve()), "--out", str(out_dir.resolve()), *options])


def chunk_split(summary: dict) -> dict:
    """Return seconds per frame and phase over a chunk (translation, start-up spread over it)."""
    count = len(summary["rendered"])
    return {**{phase: summary["timings"][phase] / count for phase in PHASES},
            "frame": summary["wall_s"] / count}


def steady_split(summary: dict) -> dict:
    """Return seconds per phase of a steady-state frame: the median over all but the first frame."""
    frames = summary["frame_timings"][1:]
    return {**{phase: statistics.median(f[phase] for f in frames) for phase in PHASES},
            "frame": statistics.median(f["seconds"] for f in frames)}


def static_masks(shot: Path, frames: range, res: tuple[int, int], camera: str) -> list[np.ndarray]:
    """Return the static-pixel masks of consecutive ``frames`` (same-seed AOV pass, today's code)."""
    from pipeline.render.stability import static_pixels
    from pipeline.render.translate import StageScene
    from pipeline.usdio.open import open_stage

    scene = StageScene(open_stage(shot), frames[0], res, camera=camera, aovs=True)
    aovs = []
    for frame in frames:
        scene.set_time(frame)
        aovs.append(scene.render_aovs(4, seed=0))
    return [static_pixels(a, b) for a, b in zip(aovs[:-1], aovs[1:])]


def flicker(summary: dict, masks: list[np.ndarray]) -> float:
    """Return the static-pixel flicker of a render's PNG frames (see ``stability.static_flicker``)."""
    from PIL import Image

    from pipeline.render.stability import static_flicker

    frames = [np.asarray(Image.open(path).convert("RGB")) for path in summary["png"]]
    return static_flicker(frames, masks)


def side_by_side(args, res: tuple[int, int]) -> dict[str, bool]:
    """Run parts 1-3 (see the module docstring); print them and return their goals."""
    from pipeline.render.image import read_exr
    from pipeline.usdio.open import open_stage

    first, last = args.chunk
    options = ["--camera", args.camera, "--threads", str(args.threads), "--res", f"{res[0]}x{res[1]}", "--denoise"]
    spp = {"baseline": args.spp, "today": args.today_spp or args.spp}
    chunk = last - first + 1
    counts = sorted({min(4, chunk), chunk})
    runs: dict[tuple[str, int], list[dict]] = {}
    with tempfile.TemporaryDirectory(prefix="bench-render-") as folder:
        codes = {"baseline": baseline_tree(args.baseline, Path(folder)), "today": ROOT}
        for repeat in range(args.repeats):
            for count in counts:
                for side, code in codes.items():  # interleaved: both see the same load
                    out = Path(folder) / f"{side}-{count}-{repeat}"
                    frames = f"{first}-{first + count - 1}"
                    runs.setdefault((side, count), []).append(run_render(
                        code, args.shot, out, options + ["--spp", str(spp[side]), "--frames", frames]))
                    print(f"  {side:<9} {count} frames: {runs[side, count][-1]['wall_s']:6.1f} s wall, "
                          f"{runs[side, count][-1]['cpu_s']:6.1f} s CPU  ({runs[side, count][-1]['load']})",
                          flush=True)
        masks = static_masks(args.shot, range(first, last + 1), res, args.camera)
        flickers = {side: flicker(runs[side, chunk][0], masks) for side in codes}
        reference = read_exr(our_reference(args.shot, open_stage(args.shot), first, first, res, args.camera,
                                           args.reference_spp, args.threads, args.cache))[0]
        errors = {side: compare(read_exr(Path(runs[side, chunk][0]["exr"][0]))[0], reference)
                  for side in codes}
    print(f"\n{args.shot} frames {first}-{last}, {args.camera}, {res[0]}x{res[1]}, "
          f"{spp['baseline']} / {spp['today']} spp + OIDN, "
          f"{args.threads} threads; baseline = code of {args.baseline}, today = {ROOT}")
    splits = {side: chunk_split(runs[side, chunk][0]) for side in codes}
    steady = steady_split(runs["today", chunk][0]) if chunk > 1 else None
    print(f"\n{'seconds per frame, mean of the chunk':<40}{'baseline':>10}{'today':>10}{'ratio':>8}"
          + (f"{'today steady':>14}" if steady else ""))
    for phase in PHASES + ("frame",):
        old, new = splits["baseline"][phase], splits["today"][phase]
        label = "whole command / frames" if phase == "frame" else phase
        print(f"{label:<40}{old:>10.3f}{new:>10.3f}{new / old if old else float('nan'):>8.2f}"
              + (f"{steady[phase]:>14.3f}" if steady else ""))
    if steady:
        print(f"(today steady: median of frames {first + 1}-{last}, which pay no start-up)")
    print(f"\n{'whole command (median of ' + str(args.repeats) + ')':<40}{'baseline':>10}{'today':>10}{'ratio':>8}")
    for count in counts:
        for measure in ("wall_s", "cpu_s"):
            old, new = (statistics.median(r[measure] for r in runs[side, count]) for side in codes)
            print(f"{f'{count} frames, {measure[:-2]} s':<40}{old:>10.1f}{new:>10.1f}{new / old:>8.2f}")
    print(f"\nerror of frame {first} vs our {args.reference_spp}-spp reference (display image):")
    for side in codes:
        print(f"  {side:<9} SSIM error {errors[side]['ssim_error']:.4f}  mean abs {errors[side]['mae']:.4f}")
    print(f"flicker (mean change on static pixels, display units, frames {first}-{last}, "
          f"{float(np.mean([m.mean() for m in masks])):.0%} of pixels static):")
    for side in codes:
        print(f"  {side:<9} {flickers[side]:.5f}")
    print(f"load now: {machine_load()}")
    tolerance = 1.0 + args.tolerance
    return {"error_not_above_baseline": errors["today"]["ssim_error"] <= errors["baseline"]["ssim_error"] * tolerance,
            "flicker_not_above_baseline": flickers["today"] <= flickers["baseline"] * tolerance}


def whole_shot(args) -> dict[str, bool]:
    """Render the shot at the preview preset (all frames, or the first ``--frames``); print the rate.

    One ``crafter-stage render`` process with ``--threads``, or with ``--workers N`` a local
    farm job (``crafter-stage farm submit``: build, chunks of ``--chunk-size``, encode) of N
    worker processes sharing the cores.
    """
    from pipeline.usdio.open import open_stage

    stage = open_stage(args.shot)
    start, end = int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode())
    total = end - start + 1
    count = min(args.frames or total, total)
    frames = f"{start}-{start + count - 1}"
    with tempfile.TemporaryDirectory(prefix="bench-whole-shot-") as folder:
        if args.workers > 1:
            how = f"farm job, {args.workers} local workers, chunks of {args.chunk_size}"
            result = run_cli(ROOT, ["farm", "submit", str(args.shot.resolve()), "--preset", "preview",
                                    "--frames", frames, "--out", folder, "--workers", str(args.workers),
                                    "--chunk", str(args.chunk_size)])
            if result["state"] != "done":
                raise SystemExit(f"the farm job failed: {result['failures']}")
            timings = None
        else:
            how = f"one process, {args.threads} threads"
            result = run_render(ROOT, args.shot, Path(folder), [
                "--preset", "preview", "--threads", str(args.threads), "--frames", frames])
            timings = result["timings"]
    wall_s = result["wall_s"]
    # The rest of the shot at this run's rate per frame; start-up counted once (in wall_s).
    per_frame = (wall_s - (timings["translate_s"] if timings else 0.0)) / count
    estimate = wall_s + per_frame * (total - count)
    print(f"\n{args.shot}: {count} of {total} frames at the preview preset, live camera, {how}")
    print(f"load before: {result['load']}\nload after:  {machine_load()}")
    print(f"whole command {wall_s:.1f} s wall, {result['cpu_s']:.1f} s CPU: "
          f"{count / wall_s * 60:.1f} frames/min, {wall_s / count:.2f} s/frame all included")
    for phase in PHASES if timings else ():
        print(f"  {phase:<12}{timings[phase]:8.1f} s  {timings[phase] / count:6.3f} s/frame")
    kind = "measured" if count == total else f"estimated from {count} frames"
    print(f"whole shot ({total} frames): {estimate / 60:.1f} min ({kind}); goal <= {WHOLE_SHOT_GOAL_S / 60:.0f} min")
    # Not the goal: what the CPU seconds would take if every core were ours and always busy.
    cores = args.threads if args.workers == 1 else (os.cpu_count() or 1)
    print(f"CPU-bound floor on {cores} idle cores: {result['cpu_s'] / count * total / cores / 60:.1f} min "
          f"({result['cpu_s'] / count:.2f} CPU-s a frame)")
    return {"whole_shot_le_20_min": estimate <= WHOLE_SHOT_GOAL_S}


def look_cost(shot: Path, res: tuple[int, int], frames: int, own: Path | None = None) -> tuple[float, float]:
    """Return the median seconds of mi.render + OIDN per frame (16 spp) before and with the look;
    with ``own``, of ``shot`` as it is and of ``own`` (the same plot with a brought character)."""
    from pipeline.cast.garments import GARMENT_NAMES
    from pipeline.render.denoise import denoise, split_channels
    from pipeline.render.translate import StageScene
    from pipeline.usdio.open import open_stage

    scenes = {}
    for look in ("before", "with"):
        stage = open_stage(own if own is not None and look == "with" else shot)
        if look == "before" and own is None:
            stage.MuteLayer(str(shot.with_name(f"{shot.stem}.layers").resolve() / "lights.usda"))
            for character in stage.GetPrimAtPath("/Shot/Cast").GetChildren():
                for name in GARMENT_NAMES:
                    if character.GetChild(name):
                        character.GetChild(name).SetActive(False)
        scenes[look] = StageScene(stage, 0, res, aovs=True)
        scenes[look].set_time(0)
        scenes[look].render(1)  # compile kernels outside the timings
    seconds = {look: [] for look in scenes}
    for frame in range(frames):
        for look, scene in scenes.items():  # interleaved: both see the same machine load
            scene.set_time(frame)
            started = time.perf_counter()
            denoise(*split_channels(scene.render(16, seed=frame)))
            seconds[look].append(time.perf_counter() - started)
    return float(np.median(seconds["before"])), float(np.median(seconds["with"]))


def _print_look(before_s: float, with_s: float, frames: int, res: tuple[int, int], what: str = "sitcom look") -> None:
    print(f"\n{what}, {res[0]}x{res[1]}, mi.render + OIDN per frame (median of {frames}, interleaved): "
          f"before {before_s:.2f} s, with {with_s:.2f} s ({with_s / before_s - 1:+.1%}); "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shot", type=Path, default=ROOT / "stages" / "demo" / "shot.usda")
    parser.add_argument("--as-is", action="store_true", help="do not `crafter-stage build` the shot first")
    parser.add_argument("--baseline", default=BASELINE, help=f"commit of the old code (default {BASELINE})")
    parser.add_argument("--chunk", default="40-47", help="frames A-B of the side-by-side chunk (default 40-47)")
    parser.add_argument("--camera", default="wide_master")
    parser.add_argument("--res", default="320x180")
    parser.add_argument("--spp", type=int, default=16, help="samples per pixel of both sides (default 16)")
    parser.add_argument("--today-spp", type=int, help="samples of today's side only (a low value shows the gates fail)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--reference-spp", type=int, default=1024)
    parser.add_argument("--cache", type=Path, default=CACHE,
                        help=f"reference cache, shared with render_vs_cycles (default {CACHE})")
    parser.add_argument("--tolerance", type=float, default=0.02,
                        help="relative slack of the error and flicker gates (noise; default 0.02)")
    parser.add_argument("--whole-shot", action="store_true", help="time the whole shot at the preview preset")
    parser.add_argument("--workers", type=int, default=1,
                        help="with --whole-shot: N > 1 renders as a local farm job of N workers")
    parser.add_argument("--chunk-size", type=int, default=8, help="with --workers: frames per farm task (default 8)")
    parser.add_argument("--frames", type=int, help="with --whole-shot: time the first N frames, extrapolate; "
                                                   "with --look-only: frames to time (default 8)")
    parser.add_argument("--look-only", metavar="SHOT", type=Path,
                        help="only the cost of the sitcom look (issue 17), on this built shot (e.g. stages/demo/shot.usda)")
    parser.add_argument("--own", metavar="SHOT", type=Path,
                        help="with --look-only: compare against this built shot of the same plot with a brought "
                             "character (e.g. stages/look/shot.usda) instead of the shot without its look")
    args = parser.parse_args()
    args.chunk = tuple(int(v) for v in args.chunk.split("-"))
    res = tuple(int(v) for v in args.res.split("x"))
    if args.look_only:
        frames = args.frames or 8
        before_s, with_s = look_cost(args.look_only, res, frames, args.own)
        _print_look(before_s, with_s, frames, res,
                    f"brought character ({args.own} vs {args.look_only})" if args.own else "sitcom look")
        return finish({"look_costs_at_most_25_percent": with_s <= 1.25 * before_s})
    if not args.as_is and cli(["build", str(args.shot)]):
        raise SystemExit(f"could not build {args.shot}")
    goals = whole_shot(args) if args.whole_shot else side_by_side(args, res)
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
