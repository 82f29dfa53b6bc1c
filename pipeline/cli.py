"""``crafter-stage``: argument parsing, exit codes and progress display — no logic.

Exit codes: 0 success, 1 a check or diff failed (or a bug), 2 a user error (an input over
a limit among them), 130 interrupted, 141 stdout closed early (``--json | head``), as
other command-line tools do. ``--json`` prints machine-readable results on stdout; human
text goes to stderr.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from pathlib import Path

from pipeline.errors import CrafterError
from pipeline.limits import check_limit, describe_limits
from pipeline.shot import PADS

SCENE_PRESETS = ("living_room", "bedroom", "cafe")


def _print_json(document) -> None:
    json.dump(document, sys.stdout, indent=2)
    sys.stdout.write("\n")


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def cmd_new(args) -> int:
    from pipeline.cast.joint_map import parse_joint_map
    from pipeline.shot import ShotParams, create_shot, parse_cast, parse_cast_files

    plot = args.plot or ""
    if args.plot_file:
        try:
            plot = Path(args.plot_file).read_text()
        except (OSError, UnicodeDecodeError) as error:
            raise CrafterError(f"cannot read the plot file ({error.__class__.__name__}); expected UTF-8 text",
                               args.plot_file) from None
    scene = args.scene
    preset, asset = (scene, None) if scene in SCENE_PRESETS else (None, Path(scene).resolve())
    if asset is not None and not asset.is_file():
        raise CrafterError(f"is neither a preset ({', '.join(SCENE_PRESETS)}) nor an existing scene file "
                           "(USD, glTF/GLB, OBJ, PLY)", f"--scene {scene}")
    labels = Path(args.labels).resolve() if args.labels else None
    if labels is not None and not labels.is_file():
        raise CrafterError("label map does not exist; expected a JSON file of names to labels",
                           f"--labels {args.labels}")
    orders_file = Path(args.orders_file).resolve() if args.orders_file else None
    params = ShotParams(plot=plot, seed=args.seed, cast=parse_cast(args.cast or ""),
                        scene_preset=preset or "living_room", scene_asset=asset, scene_labels=labels,
                        plot_backend="brackets" if orders_file else args.plot_backend,
                        orders_file=orders_file, fps=args.fps, pad=args.pad, allow_closest=args.closest,
                        cast_files=parse_cast_files(args.cast or ""), joint_map=parse_joint_map(args.map or ""))
    if params.joint_map and not params.cast_files:
        raise CrafterError("a joint map is for a character's own rigged file; name one in --cast "
                           '(e.g. "Jack:male@jack.glb")', "--map")
    path = create_shot(Path(args.shot), params, force=args.force)
    _say(f"wrote {path}")
    return 0


class _Progress:
    """One line per module on stderr: its name, then built/skipped and its time."""

    def __init__(self, quiet: bool):
        self.quiet = quiet
        self.tty = sys.stderr.isatty()

    def __call__(self, event, module, report) -> None:
        if self.quiet:
            return
        if event == "start" and self.tty:
            print(f"  {module.name:<10} building…", end="\r", file=sys.stderr, flush=True)
        elif event == "done":
            _say(f"  {module.name:<10} {report.status:<8} {report.seconds:7.2f} s  {report.path.name}")


def cmd_build(args) -> int:
    from pipeline.graph import build
    from pipeline.modules import registry
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    if shot.set_params(pad=args.pad, allow_closest=args.closest) and not args.json:
        _say(f"set crafter:pad = {shot.params.pad}, crafter:allowClosest = {shot.params.allow_closest} on {shot.path}")
    only = [name.strip() for name in args.only.split(",")] if args.only else None
    reports = build(shot, registry(), only=only, force=args.force, on_event=_Progress(args.json))
    if args.json:
        _print_json({"shot": str(shot.path), "modules": [r.to_json() for r in reports]})
    return 0


def cmd_layers(args) -> int:
    from pipeline.graph import layer_rows
    from pipeline.modules import registry
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    rows = layer_rows(shot, registry())
    if args.json:
        _print_json({"shot": str(shot.path), "layers": rows})
    else:
        for row in rows:
            seconds = "" if row["seconds"] is None else f"{row['seconds']:.2f} s"
            print(f"{row['module']:<10} {row['status']:<8} {seconds:>9}  {row['inputs_hash'][:12]}  {row['path']}")
    return 0


def cmd_cat(args) -> int:
    from pipeline.usdio.diff import flatten
    from pipeline.usdio.open import open_layer

    layer = flatten(args.layer) if args.flatten else open_layer(args.layer)
    sys.stdout.write(layer.ExportToString())
    return 0


def cmd_diff(args) -> int:
    from pipeline.usdio.diff import diff_files

    differences = diff_files(args.a, args.b, tolerance=args.tolerance)
    if args.json:
        _print_json({"equal": not differences, "tolerance": args.tolerance,
                     "differences": [d.to_json() for d in differences]})
    else:
        for difference in differences:
            print(difference)
        _say(f"{len(differences)} difference(s)" if differences else "no differences")
    return 1 if differences else 0


def cmd_check(args) -> int:
    from pipeline.check import check_shot
    from pipeline.shot import Shot

    result = check_shot(Shot(args.shot), sheet=Path(args.sheet) if args.sheet else None)
    if args.json:
        _print_json(result.to_json())
    else:
        for error in result.errors:
            print(f"error: {error}")
        for warning in result.warnings:
            print(f"warning: {warning}")
        for name, values in result.facts.get("per_character", {}).items():
            if values.get("skate_p99_cm_s") is not None:
                print(f"{name}: skate p99 {values['skate_p99_cm_s']:.2f} cm/s on its support (gate 2; "
                      f"within 2 cm of the sole: {values['skate_literal_p99_cm_s']:.2f}, not gated)")
        _say("check passed" if result.ok else f"check failed: {len(result.errors)} error(s)")
    return 0 if result.ok else 1


def cmd_objects(args) -> int:
    from pxr import Usd

    from pipeline.scene.load import describe, load_scene_grid, scene_title
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    stage = Usd.Stage.Open(str(shot.path))
    grid = load_scene_grid(stage)
    document = describe(grid)
    if args.topview:
        from pipeline.scene.topview import plot_top_view

        plot_top_view(grid, Path(args.topview), title=f"{scene_title(stage)}: walkable area and objects")
        _say(f"wrote {args.topview}")
    if args.json:
        _print_json(document)
    else:
        for obj in document["objects"]:
            seat = f"  sits at {obj['affordance']['seat_height_m']:.2f} m" if obj["affordance"] else ""
            print(f"{obj['label']:<14} {obj['path']}{seat}")
        print(f"navmesh {document['navmesh']['area_m2']:.2f} m², SDF {document['sdf']['shape']} "
              f"cells of {document['sdf']['cell_m']} m")
    return 0


def cmd_orders(args) -> int:
    from pipeline.plot.module import orders_for_scene, read_orders
    from pipeline.shot import Shot, parse_cast
    from pipeline.usdio.open import open_stage

    pad = "none"
    if args.shot:
        shot = Shot(args.shot)
        document, pad = read_orders(open_stage(shot.path)), shot.params.pad
    elif args.scene and args.plot is not None:
        check_limit("plot_characters", len(args.plot), "--plot")
        document = orders_for_scene(args.scene, args.plot, parse_cast(args.cast or ""), args.seed)
    else:
        raise CrafterError("give a SHOT, or --scene and --plot to parse a plot without one", "orders")
    if args.json:
        _print_json(document)
    else:
        for name, rows in document["characters"].items():
            print(f"{name} ({document['genders'].get(name)})")
            for index, row in enumerate(rows):
                print(f"  {index:02d} {describe_order(row, pad)}")
        for repair in document["repairs"]:
            label = "unknown action" if repair["rule"] == "unknown-action" else "repair"
            print(f"{label}: {repair['message']}")
    return 0


def describe_order(row: dict, pad: str = "none") -> str:
    """Return one orders-document row as a line a person reads: who does what to whom, where, when.

    ``pad`` is the shot's ``crafter:pad``: a walk without a target goes to a random point only with
    ``upstream``; otherwise it walks in, towards the floor's middle.
    """
    kind, target, partner = row["kind"], row["target"], row["partner"]
    words = f"'{row['text']}'" if row.get("text") else ""
    if kind == "start":
        pose = {"stand": "standing", "sit": "sitting", "lie": "lying"}.get(row.get("pose"), "standing")
        line = f"start {pose} " + (f"at {target}" if target else "near the first target")
        line += " (an entrance: comes in from beyond it)" if row.get("action") == "enter" else ""
    elif kind == "interact":
        action = row.get("action") or f"unknown {words}"
        line = {"actor": f"{action} -> {partner} (acts)", "receiver": f"{action} <- {partner} (receives)",
                "mutual": f"{action} with {partner} (both)"}.get(row.get("role"), f"{action} with {partner}")
    elif kind == "act":
        line = (row.get("action") or f"unknown action {words} (idles)") + (f" at {target}" if target else "")
        line += f" -> {partner}" if partner else ""
    elif kind == "stay":
        line = "stay" + (" until the end" if row.get("hold") else "")
    elif kind == "leave":
        line = f"leave by the {target}" if target else "leave"
    elif kind == "walk" and partner:
        line = f"walk to {partner}" + (f" (at {target})" if target else " (wherever they are)")
    else:
        aimless = " to a random point" if pad == "upstream" else " into the room (no place named: towards its middle)"
        line = kind + (f" {target}" if target else (aimless if kind == "walk" else ""))
    if row.get("pace") is not None:
        line += f" at pace {row['pace']:g}"
    timing = [f"after {other} {index:02d}" for other, index in row.get("after") or ()]
    timing += [f"with {other} {index:02d}" for other, index in row.get("together") or ()]
    line += f"  [{', '.join(timing)}]" if timing else ""
    return line + (f"  (sentence {row['sentence']})" if row.get("sentence") is not None else "")


def parse_frames(text: str | None) -> range | None:
    """Return the frames of ``"A-B"`` (inclusive) or ``"N"``; None for the whole shot."""
    if not text:
        return None
    first, _, last = text.partition("-")
    try:
        first_frame, last_frame = int(first), int(last or first)
    except ValueError:
        raise CrafterError(f"{text!r} is not a frame range like 0-47 or 12", "--frames") from None
    if first_frame < 0 or last_frame < first_frame:
        raise CrafterError(f"{text!r}: frames start at 0 and the range must not run backwards", "--frames")
    return range(first_frame, last_frame + 1)


def parse_resolution(text: str | None) -> tuple[int, int] | None:
    """Return (width, height) from ``"WxH"``; None when not given."""
    if not text:
        return None
    width, _, height = text.lower().partition("x")
    if not (width.isdigit() and height.isdigit()) or int(width) < 2 or int(height) < 2:
        raise CrafterError(f"{text!r} is not a resolution like 480x270", "--res")
    check_limit("image_side", max(int(width), int(height)), "--res")
    return int(width), int(height)


class _FrameProgress:
    """A progress bar on stderr: frames done, seconds per frame, time left."""

    def __init__(self, quiet: bool):
        self.bar = None
        self.quiet = quiet

    def __call__(self, event) -> None:
        if self.quiet:
            return
        from tqdm import tqdm

        if self.bar is None:
            self.bar = tqdm(total=event.total, unit="frame", file=sys.stderr, dynamic_ncols=True)
        self.bar.set_postfix_str(f"frame {event.frame}" + (" (done before)" if event.skipped
                                                         else f", {event.seconds:.1f} s/frame"))
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def cmd_render(args) -> int:
    from pipeline.render.job import PRESETS, render_shot
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    preset = PRESETS[args.preset]
    progress = _FrameProgress(args.json)
    try:
        summary = render_shot(shot.path, frames=parse_frames(args.frames),
                              res=parse_resolution(args.res) or preset.resolution,
                              spp=args.spp or preset.spp,
                              denoise=preset.denoise if args.denoise is None else args.denoise,
                              camera=args.camera, out_dir=Path(args.out) if args.out else None,
                              progress=progress, movie=args.movie, threads=args.threads)
    finally:
        progress.close()
    if args.json:
        _print_json(summary)
    else:
        movie = f"; movie: {summary['mp4']}; contact sheet: {summary['contact_sheet']}" if args.movie else ""
        _say(f"rendered {len(summary['rendered'])} frame(s), {len(summary['skipped'])} done before, "
             f"{summary['seconds']:.1f} s{movie}")
    return 0


def cmd_export_anim(args) -> int:
    from pipeline.cast.export import export_animation, read_name_map
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    rig = Path(args.to)
    out = Path(args.out) if args.out else rig.with_name(f"{rig.stem}.{args.character}.anim.usda")
    name_map = read_name_map(Path(args.map)) if args.map else None
    path = export_animation(shot.path, args.character, rig, out, name_map)
    if args.json:
        _print_json({"character": args.character, "rig": str(rig), "out": str(path)})
    else:
        _say(f"wrote {path}")
    return 0


def cmd_export(args) -> int:
    from pipeline.cast.export import read_name_map
    from pipeline.exchange.export import export_shot
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    name_map = read_name_map(Path(args.map)) if args.map else None
    bar = None

    def progress(step: str, done: int, total: int) -> None:
        nonlocal bar
        if args.json:
            return
        from tqdm import tqdm

        if bar is None:
            bar = tqdm(total=total, file=sys.stderr, dynamic_ncols=True, desc=f"export {args.format}")
        # Steps come in several counts (files, steps, frames sampled): show the current one.
        bar.total, bar.n = total, done
        bar.set_postfix_str(step, refresh=False)
        bar.refresh()

    try:
        result = export_shot(shot.path, args.format, to=Path(args.to) if args.to else None, character=args.character,
                             frames=parse_frames(args.frames), name_map=name_map, map_path=args.map or "--map",
                             units=args.units, up=args.up, with_scene=args.with_scene, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    errors = list(result.get("validation", {}).get("errors", []))
    if args.verify:
        from pipeline.exchange.verify import TOLERANCE_M, roundtrip

        result["roundtrip"] = roundtrip(result, name_map)
        for reader, row in result["roundtrip"].items():
            if reader != "ok" and (row["max_error_m"] > TOLERANCE_M or not row["hierarchy_ok"]):
                errors.append(f"re-imported by {reader}: joints off by up to {row['max_error_m'] * 1000:.3f} mm"
                              + ("" if row["hierarchy_ok"] else ", hierarchy or names differ"))
    if args.json:
        _print_json(result)
    else:
        for error in errors:
            print(f"error: {error}")
        _say(f"wrote {', '.join(result['files'])} ({result['seconds']:.1f} s)")
        for reader, row in result.get("roundtrip", {}).items():
            if reader != "ok":
                _say(f"  re-imported by {reader}: joints within {row['max_error_m'] * 1000:.4f} mm of the shot "
                     f"at {len(row['frames'])} frames; hierarchy {'as exported' if row['hierarchy_ok'] else 'DIFFERS'}")
    return 1 if errors else 0


def cmd_review(args) -> int:
    from pipeline.review.server import make_server
    from pipeline.shot import Shot

    shot = Shot(args.shot)
    server = make_server(shot.path, host=args.host, port=args.port, verbose=args.verbose)
    host, port = server.server_address[:2]
    url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '') else host}:{port}/"
    _say(f"reviewing {shot.path} at {url} (Ctrl-C stops)")
    if args.open:
        import webbrowser

        webbrowser.open(url)
    # A shell starts background jobs with SIGINT ignored, and children inherit that: Ctrl-C (or
    # kill -INT) must still stop the server.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        _say("review stopped")
    finally:
        server.server_close()
    return 0


class _JobProgress:
    """A progress bar on stderr while a farm job runs: frames done, tasks per state."""

    def __init__(self, quiet: bool):
        self.bar = None
        self.quiet = quiet

    def __call__(self, status: dict) -> None:
        if self.quiet:
            return
        from tqdm import tqdm

        frames, tasks = status["frames"], status["tasks"]
        if self.bar is None:
            self.bar = tqdm(unit="frame", file=sys.stderr, dynamic_ncols=True)
        self.bar.total = frames["total"]
        self.bar.n = frames["done"]
        self.bar.set_postfix_str(f"tasks {tasks['done']}/{tasks['total']} done, {tasks['running']} running, "
                                 f"{tasks['failed']} failed, {tasks['retried']} retried", refresh=False)
        self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _say_job(status: dict) -> None:
    tasks, frames = status["tasks"], status["frames"]
    rate = f", {status['frames_per_minute']:.1f} frames/min" if status["frames_per_minute"] else ""
    left = f", {status['seconds_left']:.0f} s left" if status["seconds_left"] else ""
    driver = ", its driver process is gone" if status["driver_alive"] is False else ""
    _say(f"job {status['job']} {status['state']}{driver}: tasks {tasks['done']}/{tasks['total']} done, "
         f"{tasks['running']} running, {tasks['failed']} failed, {tasks['blocked']} blocked, "
         f"{tasks['retried']} retried; frames {frames['done']}/{frames['total'] or '?'}{rate}{left}")
    for retry in status["retries"]:
        _say(f"  retried {retry['task']}: {retry['attempts']} attempts")
    for failure in status["failures"]:
        _say(f"  failed {failure['task']}: {failure['error']}")
    for shot in status["shots"]:
        _say(f"  shot {shot['shot']} {shot['state']}: {shot['mp4'] or shot['render_dir']}")
    _say(f"  job record: {status['folder']}")


def cmd_farm_submit(args) -> int:
    from pipeline.farm.job import plan_job
    from pipeline.farm.runner import submit

    job = plan_job([Path(shot) for shot in args.shots], frames=parse_frames(args.frames),
                   preset=args.preset, res=parse_resolution(args.res), spp=args.spp,
                   denoise=args.denoise, camera=args.camera, out=Path(args.out) if args.out else None,
                   chunk=args.chunk, engine=args.engine or ("dask" if args.local_cluster else None),
                   retries=args.retries, gpus=args.gpus, workers=args.local_cluster or args.workers,
                   scheduler=args.scheduler, render_threads=args.threads)
    progress = _JobProgress(args.json or args.detach)
    try:
        status = submit(job, wait=not args.detach, progress=progress)
    finally:
        progress.close()
    if args.json:
        _print_json(status)
    elif args.detach:
        _say(f"submitted job {status['job']}; follow it with `crafter-stage farm status {status['folder']}`")
    else:
        _say_job(status)
    return 0 if args.detach or status["state"] == "done" else 1


def cmd_farm_status(args) -> int:
    from pipeline.farm.job import load_job
    from pipeline.farm.runner import job_status

    status = job_status(load_job(args.job))
    if args.json:
        _print_json(status)
    else:
        _say_job(status)
    return 0


def cmd_farm_export(args) -> int:
    from pipeline.farm.job import load_job
    from pipeline.farm.openjd import export_openjd

    path = export_openjd(load_job(args.job), Path(args.openjd))
    _say(f"wrote {path} (Open Job Description, validated); run a chunk locally with "
         f"`openjd run {path} --step <shot>-render --task-param Frame=A-B`")
    return 0


def _add_quality_flags(command: argparse.ArgumentParser, frames_help: str) -> None:
    """Add the frame and quality flags that `render` and `farm submit` share."""
    command.add_argument("--preset", choices=("preview", "final"), default="preview",
                         help="preview: 320x180, 16 spp, denoised; final: 1920x1080, 256 spp (default preview)")
    command.add_argument("--res", help="resolution WxH, e.g. 640x360 (overrides the preset)")
    command.add_argument("--spp", type=int, help="samples per pixel (overrides the preset)")
    command.add_argument("--frames", help=frames_help)
    command.add_argument("--camera", help="a camera prim path, or wide_master (default: the live camera)")
    command.add_argument("--denoise", action=argparse.BooleanOptionalAction, default=None,
                         help="run Open Image Denoise (default: as the preset says)")


def parser() -> argparse.ArgumentParser:
    """Return the ``crafter-stage`` argument parser."""
    top = argparse.ArgumentParser(
        prog="crafter-stage", epilog=describe_limits(), formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plot + scene -> a USD stage, one layer per pipeline step, and a rendered clip.")
    commands = top.add_subparsers(dest="command", required=True, metavar="COMMAND")

    limits = {"epilog": describe_limits(), "formatter_class": argparse.RawDescriptionHelpFormatter}
    new = commands.add_parser("new", help="write a new shot root layer", **limits)
    new.add_argument("shot", help="path of the shot to write, e.g. stages/demo/shot.usda")
    new.add_argument("--scene", default="living_room",
                     help=f"a preset ({', '.join(SCENE_PRESETS)}) or a scene file (USD, glTF/GLB, OBJ, PLY)")
    plot = new.add_mutually_exclusive_group()
    plot.add_argument("--plot", help="the plot in prose")
    plot.add_argument("--plot-file", help="a UTF-8 text file holding the plot")
    plot.add_argument("--orders-file", help="orders in the paper's bracket syntax, one list per character")
    new.add_argument("--plot-backend", choices=("offline", "llm"), default="offline",
                     help="how the plot becomes orders (default: offline)")
    new.add_argument("--cast", help='characters, e.g. "Jack:male,Amy:female" (default: from the plot); '
                     '"Jack:male@jack.glb" brings a rigged character (.glb/.gltf/.usd/.usdc/.fbx)')
    new.add_argument("--map", help='our joint -> rig joint names for a brought character the naming conventions '
                     'miss: a JSON file ({"Hips": "pelvis"}) or pairs "Hips=pelvis,LeftUpLeg=thigh_l"')
    new.add_argument("--labels", help="JSON map of object names to class labels for an imported scene")
    new.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    new.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    new.add_argument("--force", action="store_true", help="replace an existing shot")
    new.add_argument("--pad", choices=PADS, default="none",
                     help="upstream: pad short order lists with walks to random points, as the paper's code "
                          "does (default none: idle where the plot leaves a character)")
    new.add_argument("--closest", action="store_true",
                     help="play the closest known action for one the library does not have (default: idle)")
    new.set_defaults(run=cmd_new)

    build = commands.add_parser("build", help="run the module graph, rebuilding what changed", **limits)
    build.add_argument("shot")
    build.add_argument("--only", help="comma-separated modules to run (their inputs must be built)")
    build.add_argument("--force", action="store_true", help="rebuild even unchanged modules")
    build.add_argument("--json", action="store_true", help="print a JSON report on stdout")
    build.add_argument("--pad", choices=PADS,
                       help="set the shot's crafter:pad before building (see `new --pad`)")
    build.add_argument("--closest", action=argparse.BooleanOptionalAction, default=None,
                       help="set the shot's crafter:allowClosest before building (see `new --closest`)")
    build.set_defaults(run=cmd_build)

    layers = commands.add_parser("layers", help="list the shot's generated layers")
    layers.add_argument("shot")
    layers.add_argument("--json", action="store_true")
    layers.set_defaults(run=cmd_layers)

    cat = commands.add_parser("cat", help="print a layer as text")
    cat.add_argument("layer")
    cat.add_argument("--flatten", action="store_true", help="print the composed, flattened stage")
    cat.set_defaults(run=cmd_cat)

    diff = commands.add_parser("diff", help="compare two flattened composed stages (exit 1 if they differ)")
    diff.add_argument("a")
    diff.add_argument("b")
    diff.add_argument("--tolerance", type=float, default=1e-5, help="numeric tolerance (default 1e-5)")
    diff.add_argument("--json", action="store_true")
    diff.set_defaults(run=cmd_diff)

    check = commands.add_parser("check", help="USD validators and module checks (exit 1 on failure)")
    check.add_argument("shot")
    check.add_argument("--json", action="store_true")
    check.add_argument("--sheet", metavar="PNG", help="also write a contact sheet of the animation")
    check.set_defaults(run=cmd_check)

    render = commands.add_parser("render", help="path-trace the composed stage: EXR + PNG frames, MP4, contact sheet",
                                 **limits)
    render.add_argument("shot")
    _add_quality_flags(render, frames_help="frame range A-B, inclusive (default: the whole shot)")
    render.add_argument("--out", help="output folder (default: $CRAFTER_RENDERS or renders/<shot>/)")
    render.add_argument("--threads", type=int, help="Mitsuba render threads (default: all cores)")
    render.add_argument("--no-movie", dest="movie", action="store_false",
                        help="frames only: no MP4 or contact sheet (a farm chunk)")
    render.add_argument("--json", action="store_true")
    render.set_defaults(run=cmd_render)

    export = commands.add_parser("export-anim", help="retarget a character's animation onto another UsdSkel rig")
    export.add_argument("shot")
    export.add_argument("--character", required=True, help="a character under /Shot/Cast")
    export.add_argument("--to", required=True, help="a USD file holding the target Skeleton")
    export.add_argument("--map", help="JSON map of our joint names to the rig's (default: mixamo names)")
    export.add_argument("--out", help="layer to write (default: <rig>.<character>.anim.usda beside the rig)")
    export.add_argument("--json", action="store_true")
    export.set_defaults(run=cmd_export_anim)

    exchange = commands.add_parser("export", help="write the shot as FBX, GLB, BVH or USDZ for other tools")
    exchange.add_argument("shot")
    exchange.add_argument("--format", required=True, choices=("fbx", "glb", "bvh", "usdz"),
                          help="fbx/glb: skinned characters through Blender; bvh: one skeleton file per "
                               "character; usdz: the packaged shot")
    exchange.add_argument("--to", "-o", help="file to write, or a folder for several BVH files "
                                             "(default: beside the shot)")
    exchange.add_argument("--character", help="one character under /Shot/Cast (default: the whole cast)")
    exchange.add_argument("--frames", help="frame range A-B, inclusive (default: the whole shot)")
    exchange.add_argument("--map", help='JSON map of our joint names to yours, e.g. {"Hips": "pelvis"} '
                                        "(default: mixamo names)")
    exchange.add_argument("--units", choices=("cm", "m", "mm"), help="BVH only: units of offsets and root "
                                                                     "positions (default cm)")
    exchange.add_argument("--up", choices=("y", "z"), help="BVH only: the up axis (default y)")
    exchange.add_argument("--with-scene", action="store_true",
                          help="fbx/glb/usdz: also the room and the cameras")
    exchange.add_argument("--verify", action="store_true",
                          help="re-import the files with third-party readers and compare every 10th frame's "
                               "joints with the shot (exit 1 beyond 1 mm)")
    exchange.add_argument("--json", action="store_true")
    exchange.set_defaults(run=cmd_export)

    orders = commands.add_parser("orders", help="the shot's orders, or parse a plot against a scene")
    orders.add_argument("shot", nargs="?", help="a built shot (omit to parse --plot against --scene)")
    orders.add_argument("--scene", help=f"a preset ({', '.join(SCENE_PRESETS)}) or a scene file")
    orders.add_argument("--plot", help="the plot in prose")
    orders.add_argument("--cast", help='characters, e.g. "Jack:male,Amy:female"')
    orders.add_argument("--seed", type=int, default=0)
    orders.add_argument("--json", action="store_true")
    orders.set_defaults(run=cmd_orders)

    review = commands.add_parser("review", help="serve a web page reviewing the shot layer by layer, "
                                                "with its orders, metrics, renders and a 3D view")
    review.add_argument("shot")
    review.add_argument("--host", default="127.0.0.1",
                        help="address to bind (default 127.0.0.1: this machine only; 0.0.0.0 shares it)")
    review.add_argument("--port", type=int, default=8765, help="port (default 8765; 0 picks a free one)")
    review.add_argument("--open", action="store_true", help="open the page in the default browser")
    review.add_argument("--verbose", action="store_true", help="log every request on stderr")
    review.set_defaults(run=cmd_review)

    objects = commands.add_parser("objects", help="the scene's objects, affordances, navmesh and SDF")
    objects.add_argument("shot")
    objects.add_argument("--json", action="store_true")
    objects.add_argument("--topview", metavar="PNG", help="also draw the navmesh and objects seen from above")
    objects.set_defaults(run=cmd_objects)

    farm = commands.add_parser("farm", help="render many shots as build / chunk / encode tasks on a farm engine")
    farm_commands = farm.add_subparsers(dest="farm_command", required=True, metavar="FARM_COMMAND")
    submit = farm_commands.add_parser("submit", help="submit shots as one job and wait for it (exit 1 if it fails)")
    submit.add_argument("shots", nargs="+", metavar="SHOT")
    _add_quality_flags(submit, frames_help="frame range A-B of every shot (default: each whole shot)")
    submit.add_argument("--out", help="render root: shot S renders into OUT/S/ (default: as `render`)")
    submit.add_argument("--chunk", type=int, default=8, help="frames per render task (default 8)")
    submit.add_argument("--engine", choices=("local", "dask"),
                        help="local process pool, or Dask distributed (default: local; dask with "
                             "--scheduler or --local-cluster)")
    cluster = submit.add_mutually_exclusive_group()
    cluster.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="a running Dask scheduler")
    cluster.add_argument("--local-cluster", type=int, metavar="N",
                         help="start a Dask LocalCluster of N workers on 127.0.0.1")
    submit.add_argument("--workers", type=int, help="worker processes of the local engine (default: CPU count)")
    submit.add_argument("--threads", type=int,
                        help="Mitsuba threads per task (default: local workers share this machine's "
                             "cores; with --scheduler all cores)")
    submit.add_argument("--retries", type=int, default=2, help="extra attempts per failed task (default 2)")
    submit.add_argument("--gpus", type=int, default=0, help="GPUs per task, a Dask worker resource (default 0)")
    submit.add_argument("--detach", action="store_true", help="run the job in the background and return")
    submit.add_argument("--json", action="store_true")
    submit.set_defaults(run=cmd_farm_submit)
    status = farm_commands.add_parser("status", help="tasks done / running / failed / retried, frames per minute")
    status.add_argument("job", help="the job folder `farm submit` printed (or its id)")
    status.add_argument("--json", action="store_true")
    status.set_defaults(run=cmd_farm_status)
    export = farm_commands.add_parser("export", help="write the job as an Open Job Description template")
    export.add_argument("job", help="the job folder `farm submit` printed (or its id)")
    export.add_argument("--openjd", required=True, metavar="YAML", help="template file to write")
    export.set_defaults(run=cmd_farm_export)
    return top


def main(argv: list[str] | None = None) -> int:
    """Run the CLI and return its exit code."""
    args = parser().parse_args(argv)
    try:
        code = args.run(args)
        sys.stdout.flush()
        return code
    except CrafterError as error:
        _say(f"crafter-stage {args.command}: error: {error}")
        return 2
    except BrokenPipeError:
        # The reader went away (`--json | head`): stop quietly, as other tools do, and point
        # stdout at /dev/null so the interpreter's last flush has nowhere to fail.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except KeyboardInterrupt:
        _say(f"crafter-stage {args.command}: interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
