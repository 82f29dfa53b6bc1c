"""Runs inside Blender's Python (PyPI ``bpy``): import a composed shot and render frames with Cycles.

Started by ``bench/render_vs_cycles.py`` through :func:`pipeline.exchange.blender.run_job`
(``python cycles_job.py REQUEST.json``), so it imports nothing from ``pipeline`` but the
job protocol of :mod:`pipeline.exchange.blender_job` (one ``crafter-job: {json}`` line per step,
the last holding ``{"result": ...}``).

Request: ``{"job": "cycles", "usd", "out_dir", "first", "last", "resolution": [w, h], "spp",
"denoise", "max_bounces", "threads", "camera": {"to_world", "fov_x_deg", "clip"},
"dome": {"texture", "radiance", "to_world"} | null}``. ``camera`` is the pipeline's View
(``to_world`` (4, 4) USD-camera-to-world, column vectors, metres): the wide master is computed
by the pipeline, not a USD prim, so Blender gets it as a camera object. ``dome`` stands in for
the UsdLux DomeLight, which Blender 5.0.1's USD import drops: an environment texture turned to
the pipeline's lat-long convention (``to_world`` is the Mitsuba envmap's light-to-world).

The frames render as one animation (``render.render(animation=True)``, what ``blender -b -a``
does), each written as a half-float EXR (``<out_dir>/cycles.<frame:04d>.exr``, linear Rec.709).
Result: ``{"import_s", "frames": [{"frame", "seconds", "render_s", "exr"}], "blender"}``, where
``seconds`` is the frame's wall time from the previous frame's write (the first: from the start of
the animation render) and ``render_s`` the path tracing and denoising, from Cycles' first
``Sample`` status to its ``Finished``.
"""
import json
import math
import sys
import time
from pathlib import Path

import bpy
from mathutils import Matrix

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "pipeline" / "exchange"))
from blender_job import _empty_scene, _say  # noqa: E402

# Mitsuba's envmap looks up u = atan2(x, -z) / 2pi, v = acos(y) / pi in light space (pole +Y,
# image centre +Z); Cycles' equirectangular u = 1/2 - atan2(y, x) / 2pi, v from +Z (centre +X).
# This rotation takes a Mitsuba light-space direction to the Cycles one with the same (u, v).
_MITSUBA_TO_CYCLES_LATLONG = Matrix(((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)))


def _camera(scene, view: dict) -> None:
    data = bpy.data.cameras.new("wide_master")
    data.sensor_fit = "HORIZONTAL"
    data.angle = math.radians(view["fov_x_deg"])
    data.clip_start, data.clip_end = view["clip"]
    camera = bpy.data.objects.new("wide_master", data)
    scene.collection.objects.link(camera)
    # Blender's camera looks along local -Z with +Y up, as USD's does.
    camera.matrix_world = Matrix(view["to_world"])
    scene.camera = camera


def _dome(scene, dome: dict) -> None:
    """Make the world the dome: its lat-long texture times its radiance, or a constant colour."""
    world = bpy.data.worlds.new("Dome")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    background = nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = 1.0
    links.new(background.outputs["Background"], nodes.new("ShaderNodeOutputWorld").inputs["Surface"])
    if dome["texture"] is None:
        background.inputs["Color"].default_value = list(dome["radiance"]) + [1.0]
    else:
        coordinates = nodes.new("ShaderNodeTexCoord")
        mapping = nodes.new("ShaderNodeMapping")
        mapping.vector_type = "VECTOR"
        light_to_world = Matrix(dome["to_world"]).to_3x3()
        mapping.inputs["Rotation"].default_value = (_MITSUBA_TO_CYCLES_LATLONG
                                                    @ light_to_world.inverted()).to_euler("XYZ")
        texture = nodes.new("ShaderNodeTexEnvironment")
        texture.image = bpy.data.images.load(dome["texture"])
        texture.interpolation = "Linear"
        radiance = nodes.new("ShaderNodeVectorMath")
        radiance.operation = "MULTIPLY"
        radiance.inputs[1].default_value = dome["radiance"]
        links.new(coordinates.outputs["Generated"], mapping.inputs["Vector"])
        links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
        links.new(texture.outputs["Color"], radiance.inputs[0])
        links.new(radiance.outputs["Vector"], background.inputs["Color"])
    scene.world = world


def _settings(scene, request: dict) -> None:
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = int(request["spp"])
    cycles.use_adaptive_sampling = False  # exactly spp samples in every pixel, as ours
    cycles.use_animated_seed = True  # a new noise pattern per frame, as ours (seed = frame)
    cycles.max_bounces = int(request["max_bounces"])
    cycles.use_denoising = bool(request["denoise"])
    cycles.denoiser = "OPENIMAGEDENOISE"
    scene.render.threads_mode = "FIXED"
    scene.render.threads = int(request["threads"])
    scene.render.resolution_x, scene.render.resolution_y = request["resolution"]
    scene.render.resolution_percentage = 100
    image = scene.render.image_settings
    image.file_format, image.color_mode, image.color_depth, image.exr_codec = "OPEN_EXR", "RGB", "16", "ZIP"
    scene.render.filepath = str(Path(request["out_dir"]) / "cycles.####")


def cycles(request: dict) -> dict:
    """Import the shot, set Cycles up as asked and render frames first..last; return timings."""
    started = time.perf_counter()
    scene = _empty_scene()
    bpy.ops.wm.usd_import(filepath=request["usd"], import_skeletons=True, import_blendshapes=False,
                          import_guide=False, import_proxy=False, import_render=True,
                          import_cameras=False, import_lights=True, set_frame_range=False)
    _camera(scene, request["camera"])
    if request.get("dome"):
        _dome(scene, request["dome"])
    _settings(scene, request)
    scene.frame_start, scene.frame_end = int(request["first"]), int(request["last"])
    import_s = time.perf_counter() - started
    total = scene.frame_end - scene.frame_start + 1
    _say(step="render with Cycles", done=0, total=total)
    frames, marks = [], {"last": None, "sampling": None, "render_s": None}

    def on_stats(stats: str, *_) -> None:
        if "| Sample " in stats and marks["sampling"] is None:
            marks["sampling"] = time.perf_counter()
        elif stats.endswith("| Finished") and marks["sampling"] is not None:
            marks["render_s"] = time.perf_counter() - marks["sampling"]

    def on_pre(changed_scene, *_) -> None:
        marks["sampling"] = marks["render_s"] = None

    def on_write(changed_scene, *_) -> None:
        now = time.perf_counter()
        frame = changed_scene.frame_current
        frames.append({"frame": frame, "seconds": now - marks["last"], "render_s": marks["render_s"],
                       "exr": str(Path(request["out_dir"]) / f"cycles.{frame:04d}.exr")})
        marks["last"] = now
        _say(step="render with Cycles", done=len(frames), total=total)

    handlers = bpy.app.handlers
    handlers.render_stats.append(on_stats)
    handlers.render_pre.append(on_pre)
    handlers.render_write.append(on_write)
    marks["last"] = time.perf_counter()
    bpy.ops.render.render(animation=True)
    if len(frames) != total:
        raise RuntimeError(f"Cycles wrote {len(frames)} of {total} frames to {request['out_dir']}")
    return {"import_s": import_s, "frames": frames, "blender": bpy.app.version_string}


if __name__ == "__main__":
    with open(sys.argv[1]) as handle:
        job_request = json.load(handle)
    if job_request.get("job") != "cycles":
        raise SystemExit(f"{sys.argv[1]}: job {job_request.get('job')!r} is not 'cycles'")
    _say(result=cycles(job_request))
