"""Render benchmark on the living_room preset (with the cast when it builds), one run:

1. per-frame time split: translation (amortised over the chunk) + skinning/posing + I/O
   (display transform, EXR and PNG writes) versus ``mi.render``; goal overhead <= 5 %;
2. 16 spp + OIDN versus 64 spp raw, error against a 1024 spp reference; goal: denoised has
   lower error at >= 3x less time;
3. the cost of the sitcom look (issue 17): the same frames rendered, interleaved, as the shot
   was before it (the lighting layer muted, the garments, hair and eyes deactivated) and as it
   is; goal: mi.render + OIDN per frame grows <= 25 % (``--own``: a shot with a brought character
   against the same plot with the default cast, same goal).

Run: ``.venv/bin/python bench/render.py [--res 480x270] [--frames 8] [--reference-spp 512]``
(the preview preset's size; about ten minutes on 2 cores).
"""
import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench.scenarios.goals import finish  # noqa: E402
from pipeline.cli import main as cli  # noqa: E402
from pipeline.render.denoise import denoise, split_channels  # noqa: E402
from pipeline.render.job import render_shot  # noqa: E402
from pipeline.render.translate import StageScene  # noqa: E402
from pipeline.usdio.open import open_stage  # noqa: E402


def relative_error(image: np.ndarray, reference: np.ndarray) -> float:
    """Return the mean absolute error relative to the reference's mean (dimensionless)."""
    return float(np.mean(np.abs(image - reference)) / np.mean(reference))


def look_cost(shot: Path, res: tuple[int, int], frames: int, own: Path | None = None) -> tuple[float, float]:
    """Return the median seconds of mi.render + OIDN per frame (16 spp) before and with the look;
    with ``own``, of ``shot`` as it is and of ``own`` (the same plot with a brought character)."""
    from pipeline.cast.garments import GARMENT_NAMES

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
    parser.add_argument("--res", default="480x270")
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--reference-spp", type=int, default=512)
    parser.add_argument("--look-only", metavar="SHOT", type=Path,
                        help="only part 3, on this built shot (e.g. stages/demo/shot.usda)")
    parser.add_argument("--own", metavar="SHOT", type=Path,
                        help="with --look-only: compare against this built shot of the same plot with a brought "
                             "character (e.g. stages/look/shot.usda) instead of the shot without its look")
    args = parser.parse_args()
    res = tuple(int(v) for v in args.res.split("x"))
    if args.look_only:
        before_s, with_s = look_cost(args.look_only, res, args.frames, args.own)
        _print_look(before_s, with_s, args.frames, res,
                    f"brought character ({args.own} vs {args.look_only})" if args.own else "sitcom look")
        return finish({"look_costs_at_most_25_percent": with_s <= 1.25 * before_s})
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "bench" / "shot.usda"
        if cli(["new", str(shot), "--scene", "living_room", "--cast", "Jack:male,Amy:female"]) or \
                cli(["build", str(shot)]):
            raise SystemExit("could not build the living_room shot")
        summary = render_shot(shot, frames=range(args.frames), res=res, spp=16, denoise=True,
                              out_dir=Path(tmp) / "out", movie=False)
        t = summary["timings"]
        frames = len(summary["rendered"])
        overhead = t["translate_s"] + t["pose_s"] + t["display_s"] + t["write_s"]
        print(f"living_room {res[0]}x{res[1]}, {frames} frames, 16 spp + OIDN, "
              f"2 skinned characters")
        print(f"{'per frame':<34}{'seconds':>9}{'share of mi.render':>20}")
        for label, seconds in (("translation (once / frames)", t["translate_s"]),
                               ("skinning + pose + params.update", t["pose_s"]),
                               ("I/O: display, EXR, PNG", t["display_s"] + t["write_s"]),
                               ("overhead total", overhead),
                               ("OIDN denoise", t["denoise_s"]),
                               ("mi.render", t["render_s"])):
            print(f"{label:<34}{seconds / frames:>9.3f}{seconds / t['render_s']:>19.1%}")

        scene = StageScene(open_stage(shot), 0, res, aovs=True)
        scene.set_time(0)
        scene.render(1)  # compile kernels outside the timings
        started = time.perf_counter()
        reference = scene.render(args.reference_spp, seed=7)[..., :3]
        reference_s = time.perf_counter() - started
        started = time.perf_counter()
        raw = scene.render(64, seed=1)[..., :3]
        raw_s = time.perf_counter() - started
        started = time.perf_counter()
        color, albedo, normal = split_channels(scene.render(16, seed=2))
        cheap_render_s = time.perf_counter() - started
        started = time.perf_counter()
        denoised = denoise(color, albedo, normal)
        oidn_s = time.perf_counter() - started
        print(f"\nerror vs {args.reference_spp} spp reference ({reference_s:.1f} s), same box filter")
        print(f"{'variant':<22}{'seconds':>9}{'rel. error':>12}")
        print(f"{'64 spp raw':<22}{raw_s:>9.2f}{relative_error(raw, reference):>12.4f}")
        print(f"{'16 spp raw':<22}{cheap_render_s:>9.2f}{relative_error(color, reference):>12.4f}")
        print(f"{'16 spp + OIDN':<22}{cheap_render_s + oidn_s:>9.2f}"
              f"{relative_error(denoised, reference):>12.4f}")
        print(f"speed-up of 16 spp + OIDN over 64 spp raw: {raw_s / (cheap_render_s + oidn_s):.2f}x")
        before_s, with_s = look_cost(shot, res, args.frames)
        _print_look(before_s, with_s, args.frames, res)
    return finish({"overhead_le_5_percent_of_render": overhead <= 0.05 * t["render_s"],
                   "denoised_error_below_64spp": relative_error(denoised, reference) < relative_error(raw, reference),
                   "denoised_3x_faster_than_64spp": raw_s >= 3 * (cheap_render_s + oidn_s),
                   "look_costs_at_most_25_percent": with_s <= 1.25 * before_s})


if __name__ == "__main__":
    sys.exit(main())
