"""The motion module's build: every character's orders -> clip files and raw timelines.

Writes ``motion/<Char>/<NN>_<generator>.usdc`` (one SkelAnimation per order segment, NN the
order index) atomically, and returns the ``motion/<Char>.usda`` timelines for the graph
to save and add to the layer stack.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import json

import numpy as np
from pxr import Sdf, Vt

from pipeline.graph import BuildContext, Module, Output
from pipeline.errors import MotionError
from pipeline.motion.generators import GENERATOR_FOR_KIND, Task, get_generator, get_pair_generator, initial_state
from pipeline.motion.types import concatenate
from pipeline.shot import Shot
from pipeline.usdio.atomic import save_layer
from pipeline.usdio.motion import clip_layer, timeline_layer

MOTION_DIR = "motion"
CAST_PATH = "/Shot/Cast"


def animate_cast(orders: dict, bodies: dict, scene, fps: float,
                 rng_factory: Callable[[str, int], np.random.Generator], starts: dict | None = None,
                 aware: bool = True) -> dict:
    """Return ``{character: (Motion, order_frames)}`` for every character, in name order.

    Each character's orders run in turn until it reaches an ``interact`` order; when both
    partners stand at their matching interact orders (the k-th between them), the pair
    generator animates both at once. A is the partner first in name order; B walks to A.

    Parameters
    ----------
    orders : dict of str to list of (Order, ObjectInfo or None)
    bodies : dict of str to BodyModel
    scene : SceneGrid
    fps : float
    rng_factory : callable
        ``rng_factory(character, order_index)``; index -1 seeds the start position.
    starts : dict of str to (xy, yaw), optional
        Start positions; default a random walkable point per character.
    aware : bool
        Scene-aware interactions (False only for the benchmark's baseline).
    """
    names = sorted(orders)
    states = {name: initial_state(bodies[name], scene, rng_factory(name, -1), name, (starts or {}).get(name))
              for name in names}
    tasks = {name: [Task(order, index, name, target, fps, first=index == 0)
                    for index, (order, target) in enumerate(orders[name])] for name in names}
    clips = {name: [] for name in names}
    order_frames = {name: [] for name in names}
    frame = {name: 0 for name in names}
    cursor = {name: 0 for name in names}

    def add(name, clip):
        start = frame[name]
        clips[name].append(clip)
        frame[name] += clip.frames
        states[name] = clip.end_state
        return start

    while True:
        for name in names:
            while cursor[name] < len(tasks[name]) and tasks[name][cursor[name]].order.kind != "interact":
                task = tasks[name][cursor[name]]
                clip = get_generator(GENERATOR_FOR_KIND[task.order.kind])(
                    task, states[name], scene, bodies[name], rng_factory(name, task.index))
                if clip.end_state is None or clip.frames == 0:
                    raise MotionError("the generator returned no frames or no end state", where=task.where)
                start = add(name, clip)
                order_frames[name].append((start, frame[name]))
                cursor[name] += 1
        waiting = [name for name in names if cursor[name] < len(tasks[name])]
        if not waiting:
            break
        pair = None
        for name in waiting:
            task = tasks[name][cursor[name]]
            partner = task.order.partner
            if partner not in tasks:
                raise MotionError(f"partner {partner!r} is not in the cast", where=task.where)
            other = tasks[partner][cursor[partner]] if cursor[partner] < len(tasks[partner]) else None
            if other is not None and other.order.kind == "interact" and other.order.partner == name:
                pair = (name, partner) if name < partner else (partner, name)
                break
        if pair is None:
            task = tasks[waiting[0]][cursor[waiting[0]]]
            raise MotionError(f"{task.order.partner} never reaches a matching interaction with "
                              f"{task.character}; give both the same number of interactions, in the same order",
                              where=task.where)
        a, b = pair
        pair_tasks = (tasks[a][cursor[a]], tasks[b][cursor[b]])
        generated = get_pair_generator(GENERATOR_FOR_KIND["interact"])(
            pair_tasks, (states[a], states[b]), (frame[a], frame[b]), scene, (bodies[a], bodies[b]),
            rng_factory(a, pair_tasks[0].index), aware=aware)
        for name, parts in zip(pair, generated):
            start = frame[name]
            for clip in parts:
                add(name, clip)
            order_frames[name].append((start, frame[name]))
            cursor[name] += 1
    results = {}
    for name in names:
        if not clips[name]:
            raise MotionError("the character has no orders", where=name)
        results[name] = (concatenate(clips[name]), order_frames[name])
    return results


@dataclass
class MotionBuild:
    """What :func:`build_motion` made.

    ``layers``: ``motion/<Char>.usda`` -> its timeline layer (not yet saved); ``assets``:
    the clip files written; ``order_frames``: each order's ``[start, end)`` frames per
    character; ``checks``: what each character's clips promise (goals reached, seats
    taken) for the metrics; ``end_frame``: the last frame of the longest timeline.
    """

    layers: dict
    assets: list
    order_frames: dict
    checks: dict
    end_frame: int


def build_motion(orders: dict, bodies: dict, scene, fps: float,
                 rng_factory: Callable[[str, int], np.random.Generator], out_dir: Path,
                 starts: dict | None = None):
    """Animate every character and write its clip files.

    Parameters
    ----------
    orders : dict of str to list of (Order, ObjectInfo or None)
    bodies : dict of str to BodyModel
    scene : SceneGrid
    fps : float
    rng_factory : callable
        ``rng_factory(character, order_index) -> numpy.random.Generator``.
    out_dir : Path
        The shot's layers folder; clips go under ``out_dir / "motion" / <Char>/``.
    starts : dict of str to (xy, yaw), optional

    Returns
    -------
    MotionBuild
    """
    out_dir = Path(out_dir)
    layers, assets, order_frames, checks, end_frame = {}, [], {}, {}, 0
    for name, (motion, frames) in animate_cast(orders, bodies, scene, fps, rng_factory, starts).items():
        clips = []
        for segment in motion.segments:
            relative = f"{name}/{segment.order_index:02d}_{segment.generator}.usdc"
            layer = clip_layer(bodies[name], motion.joint_rotations[segment.start:segment.end],
                               motion.root_translation[segment.start:segment.end], segment.start, fps)
            assets.append(save_layer(layer, out_dir / MOTION_DIR / relative))
            clips.append((f"./{relative}", segment.start, segment.end - 1))
        timeline = timeline_layer(f"{CAST_PATH}/{name}/Anim", clips, fps)
        timeline.customLayerData = {"crafter_segments": Vt.StringArray(
            [f"{s.order_index}:{s.generator}:{s.start}-{s.end}" for s in motion.segments])}
        layers[f"{MOTION_DIR}/{name}.usda"] = timeline
        order_frames[name] = frames
        checks[name] = motion.checks
        end_frame = max(end_frame, motion.frames - 1)
    return MotionBuild(layers, assets, order_frames, checks, end_frame)



def _orders_with_targets(stage, scene) -> dict:
    """Return ``{character: [(Order, ObjectInfo or None)]}`` from the composed orders."""
    from pipeline.plot.module import read_orders
    from pipeline.plot.orders import Order

    document = read_orders(stage)
    objects = {obj.prim_path: obj for obj in scene.objects}
    return {name: [(Order(row["kind"], row["target"], row["text"], row["partner"]),
                    objects.get(row["target_path"])) for row in rows]
            for name, rows in document["characters"].items()}


def _order_frames_layer(order_frames: dict, checks: dict) -> Sdf.Layer:
    """Return the layer with every order's startFrame/endFrame (inclusive), each character's
    motion checks (JSON lines in ``crafter:motionChecks``) for the metrics, and on interact
    orders the library interaction matched (``crafter:interaction``) with its similarity
    (``crafter:similarity``)."""
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    for name, character_checks in checks.items():
        spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}")
        Sdf.AttributeSpec(spec, "crafter:motionChecks", Sdf.ValueTypeNames.StringArray).default = Vt.StringArray(
            [json.dumps(check, sort_keys=True, default=_json_number) for check in character_checks])
    for name, frames in order_frames.items():
        for index, (start, end) in enumerate(frames):
            spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}/Order_{index:02d}")
            for attribute, value in (("crafter:startFrame", start), ("crafter:endFrame", end - 1)):
                Sdf.AttributeSpec(spec, attribute, Sdf.ValueTypeNames.Int).default = int(value)
    for name, character_checks in checks.items():
        for check in character_checks:
            if check["kind"] != "interaction":
                continue
            spec = Sdf.CreatePrimInLayer(layer, f"/Shot/Orders/{name}/Order_{check['order_index']:02d}")
            Sdf.AttributeSpec(spec, "crafter:interaction", Sdf.ValueTypeNames.String).default = check["interaction"]
            Sdf.AttributeSpec(spec, "crafter:similarity", Sdf.ValueTypeNames.Float).default = float(check["similarity"])
    return layer


def build_motion_module(context: BuildContext) -> Output:
    """Graph entry: animate the cast from the orders in the scene (``motion.usda`` + timelines)."""
    from pipeline.usdio.skel import read_bodies
    from pipeline.scene.load import load_scene_grid

    stage = context.input_stage("cast", "orders", "scene")
    scene = load_scene_grid(stage)
    orders = _orders_with_targets(stage, scene)
    bodies = read_bodies(stage)
    built = build_motion(orders, bodies, scene, context.shot.params.fps,
                         lambda name, index: context.rng(name, index), context.layers_dir)
    return Output(layer=_order_frames_layer(built.order_frames, built.checks), sublayers=built.layers,
                  assets=built.assets, end_frame=built.end_frame)


def _json_number(value):
    return value.tolist() if hasattr(value, "tolist") else float(value)


def motion_params(shot: Shot) -> dict:
    """Return the shot parameters the motion depends on."""
    return {"fps": shot.params.fps}


MOTION = Module(name="motion", version="5", layer="motion.usda", strength=50,
                inputs=("scene", "orders", "cast"), params=motion_params, build=build_motion_module)
