"""The orders module: plot (or bracket orders) + scene labels -> ``orders.usda``.

Writes ``/Shot/Orders/<Char>/Order_<NN>`` CrafterOrder prims (kind, target rel to the
concrete scene object, text, partner rel, role, action, pose, hold, after/together rels to
other characters' orders, pace, sentence, index), each character's gender, the plot the orders came from
(given or generated) and every repair made, so nothing changes silently.
"""
from __future__ import annotations

from collections.abc import Mapping

import json
import os
from dataclasses import asdict

import numpy as np
from pxr import Sdf, Usd

from pipeline.errors import OrderError
from pipeline.graph import BuildContext, Module, Output
from pipeline.limits import check_limit
from pipeline.plot.labels import SceneLabels, choose_instance
from pipeline.plot.orders import OrderSet, Repair
from pipeline.seeding import seeded_rng
from pipeline.shot import Shot
from pipeline.usdio.atomic import file_sha256

ORDERS_PATH = Sdf.Path("/Shot/Orders")
CAST_PATH = Sdf.Path("/Shot/Cast")
SCENE_PATH = Sdf.Path("/Shot/Scene")
# Structural objects are not destinations a plot names.
NOT_TARGETS = {"wall", "ceiling"}


def orders_params(shot: Shot) -> dict:
    """Return the shot parameters the orders depend on."""
    params = shot.params
    found = {"plot": params.plot, "cast": params.cast, "backend": params.plot_backend, "pad": params.pad}
    if params.plot_backend == "brackets":
        if params.orders_file is None or not params.orders_file.is_file():
            raise OrderError("plotBackend is brackets but crafter:ordersFile names no existing file; "
                             "pass --orders-file to `crafter-stage new`", str(params.orders_file or shot.path))
        found["orders_file_sha256"] = file_sha256(params.orders_file)
    if params.plot_backend == "llm":
        found["llm"] = {key: os.environ.get(key, "") for key in ("CRAFTER_LLM_URL", "CRAFTER_LLM_MODEL")}
    return found


class FootprintCentres(Mapping):
    """Instance name -> the centre of its footprint (x, y), metres, world space, measured when first asked
    (a room's ``SceneObject`` measures its bounds from its meshes: about 1 ms an object, too slow for
    every plot; an object table's ``ObjectInfo`` carries them)."""

    def __init__(self, objects) -> None:
        self._objects = {obj.name: obj for obj in objects}
        self._found: dict[str, tuple[float, float]] = {}

    def __getitem__(self, name: str) -> tuple[float, float]:
        if name not in self._found:
            obj = self._objects[name]
            bounds = obj.bounds if hasattr(obj, "bounds") else obj.world_bounds()
            self._found[name] = (float(bounds[:, 0].mean()), float(bounds[:, 1].mean()))
        return self._found[name]

    def __iter__(self):
        return iter(self._objects)

    def __len__(self) -> int:
        return len(self._objects)


def scene_labels(objects, places=None) -> SceneLabels:
    """Return the SceneLabels (label -> instance names, instance -> footprint centre, room word -> places)
    of an object table (``ObjectInfo`` rows) or of a room's ``SceneObject`` list.

    ``places`` : the scene's ``pipeline.scene.rooms.Place`` list, None when its rooms are unknown; a place's
    instance is its path under ``/Shot/Scene`` (``Rooms/Bedroom``).
    """
    from pipeline.scene.rooms import ROOMS_PATH

    instances: dict[str, list[str]] = {}
    kept = [obj for obj in objects if obj.label not in NOT_TARGETS]
    for obj in kept:
        instances.setdefault(obj.label, []).append(obj.name)
    if places is None:
        return SceneLabels(instances, FootprintCentres(kept))
    under = Sdf.Path(ROOMS_PATH).MakeRelativePath(SCENE_PATH)
    words: dict[str, tuple[str, ...]] = {}
    for place in places:
        words[place.word] = (*words.get(place.word, ()), str(under.AppendChild(place.name)))
    anchors = {str(under.AppendChild(place.name)): place.anchors for place in places}
    return SceneLabels(instances, FootprintCentres(kept), words, len({place.index for place in places}), anchors)


def make_orders(plot: str, cast: dict[str, str], backend: str, orders_text: str | None,
                labels: SceneLabels, rng: np.random.Generator, pad: str = "none") -> OrderSet:
    """Return validated orders from any backend (offline parser, LLM, bracket syntax).

    ``pad`` is the shot's ``crafter:pad``: ``upstream`` pads short lists with walks to
    random points as the paper's code does; ``none`` adds nothing the plot did not say.
    """
    from pipeline.plot.validate import validate_and_repair

    if backend == "brackets":
        from pipeline.plot.brackets import parse_orders

        orders = parse_orders(orders_text or "", labels, names=list(cast) or None)
        orders.genders = {**orders.genders, **cast}
        return name_described_interactions(validate_and_repair(orders, labels, pad=pad))
    if backend == "llm":
        from pipeline.plot.llm import llm_generate, llm_orders

        orders = llm_orders(plot, cast, labels, pad=pad) if plot.strip() else llm_generate(cast, labels, pad=pad)
        return name_described_interactions(orders)
    from pipeline.plot.parser import parse_plot

    if not plot.strip():
        from pipeline.plot.generate import generate_plot

        plot = generate_plot(labels, rng, cast or None)
    return validate_and_repair(parse_plot(plot, cast, labels), labels, pad=pad)


def name_described_interactions(orders: OrderSet) -> OrderSet:
    """Return the orders with each described interaction named by the library action it describes.

    Bracket and LLM orders describe an interaction in words ("the two people hug each other.")
    instead of naming it. A description that matches a library action at
    ``DESCRIBED_INTERACTION_THRESHOLD`` or more gets that action, with a repair line saying so;
    one that does not stays unnamed (the build idles there unless ``--closest``) and its repair
    lists the closest actions. Nothing is replaced silently.
    """
    from dataclasses import replace

    from pipeline.plot.lexicon import DESCRIBED_INTERACTION_THRESHOLD, closest_interactions

    for name, character_orders in orders.characters.items():
        for index, order in enumerate(character_orders):
            if order.kind != "interact" or order.action or not order.text:
                continue
            closest = closest_interactions(order.text)
            listed = ", ".join(f"{known} ({score:.2f})" for known, score in closest)
            action, score = closest[0]
            if score >= DESCRIBED_INTERACTION_THRESHOLD:
                character_orders[index] = replace(order, action=action)
                orders.repairs.append(Repair(name, index, "described-interaction",
                                             f"{name}: '{order.text}' plays the library's {action} ({score:.2f})"))
            else:
                orders.repairs.append(Repair(
                    name, index, "unknown-action",
                    f"{name}: no action in the library does '{order.text}'; the build idles there unless "
                    f"--closest allows the nearest; closest: {listed}"))
    return orders


def ground(orders: OrderSet, labels: SceneLabels, rng_for) -> dict[str, list[str | None]]:
    """Return each order's concrete scene instance (None for random points, interactions).

    A label the plot comes back to is the instance it was the first time: in a scene with two windows "walks to the
    window and looks out of it" is one window. Each character keeps their own (the chair they left is the chair they
    go back to); a place that is no seat is the same for everyone ("Amy is at the window. Tom joins her at the
    window"), while seats are drawn for each (two sitters "on a chair" need two chairs): a seat one sits or lies on
    is left to them while another of its label is free, and a seat at a table another sits at is at their table
    (:func:`pipeline.plot.labels.choose_instance`)."""
    seats = set(labels.sittable()) | set(labels.lieable())
    chosen: dict[str, list[str | None]] = {}
    shared: dict[str, str] = {}
    seated: set[str] = set()  # seat instances the characters before this one sit or lie on
    for name, character_orders in orders.characters.items():
        previous, picks, own = None, [], {}
        taken = frozenset(seated)
        for index, order in enumerate(character_orders):
            near = orders.seats_at.get((name, order.target))
            _, pick = choose_instance(order, labels, rng_for(name, index), previous, near, taken)
            known = own.get(order.target) or (shared.get(order.target) if order.target not in seats else None)
            if pick is not None and known is not None and near is None and order.kind not in ("sit", "lie", "stand"):
                pick = known
            if pick is not None:
                own.setdefault(order.target, pick)
                if order.target not in seats:
                    shared.setdefault(order.target, pick)
                elif order.kind in ("sit", "lie") or order.kind == "start" and order.pose in ("sit", "lie"):
                    seated.add(pick)
            picks.append(pick)
            previous = pick if pick is not None else previous
        chosen[name] = picks
    return chosen


def instance_path(instance: str) -> Sdf.Path:
    """Return the prim path of a chosen instance: an object's name, or a place's path under ``/Shot/Scene``
    (``Rooms/Bedroom``)."""
    return SCENE_PATH.AppendPath(instance) if "/" in instance else SCENE_PATH.AppendChild(instance)


def orders_json(orders: OrderSet, instances: dict[str, list[str | None]]) -> dict:
    """Return the ``crafter-stage orders --json`` document."""
    document = orders.to_json()
    for name, rows in document["characters"].items():
        for row, instance in zip(rows, instances[name]):
            row["target_path"] = str(instance_path(instance)) if instance else None
    document["plot"] = orders.plot
    document["genders"] = dict(orders.genders)
    return document


def build_orders(context: BuildContext) -> Output:
    """Build ``orders.usda`` for the shot."""
    from pipeline.scene.load import object_table, place_table

    params = context.params
    scene = context.input_stage("scene")
    labels = scene_labels(object_table(scene), place_table(scene))
    orders_text = None
    if params["backend"] == "brackets":
        orders_text = context.shot.params.orders_file.read_text()
    orders = make_orders(params["plot"], params["cast"], params["backend"], orders_text, labels,
                         context.rng("plot"), params["pad"])
    check_limit("characters", len(orders.characters), "the plot")
    for name, character_orders in orders.characters.items():
        check_limit("orders_per_character", len(character_orders), name)
    instances = ground(orders, labels, lambda name, index: context.rng(name, index))
    return Output(layer=orders_layer(orders, instances, params["backend"]))


def orders_layer(orders: OrderSet, instances: dict[str, list[str | None]], backend: str) -> Sdf.Layer:
    """Return the orders as an anonymous layer (DESIGN §3 namespace)."""
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    stage = Usd.Stage.Open(layer)
    stage.OverridePrim("/Shot")
    root = stage.DefinePrim(ORDERS_PATH, "Scope")
    root.CreateAttribute("crafter:plot", Sdf.ValueTypeNames.String, custom=True).Set(orders.plot)
    root.CreateAttribute("crafter:plotBackend", Sdf.ValueTypeNames.Token, custom=True).Set(backend)
    root.CreateAttribute("crafter:repairs", Sdf.ValueTypeNames.StringArray, custom=True).Set(
        [json.dumps(asdict(repair), sort_keys=True) for repair in orders.repairs])
    for name, character_orders in orders.characters.items():
        character = stage.DefinePrim(ORDERS_PATH.AppendChild(name), "Scope")
        gender = orders.genders.get(name)
        if gender not in ("male", "female"):
            raise OrderError(f"the gender of {name} is unknown; give it with --cast \"{name}:female\"",
                             where=name)
        character.CreateAttribute("crafter:gender", Sdf.ValueTypeNames.Token, custom=True).Set(gender)
        for index, (order, instance) in enumerate(zip(character_orders, instances[name])):
            prim = stage.DefinePrim(order_path(name, index), "CrafterOrder")
            prim.GetAttribute("crafter:kind").Set(order.kind)
            prim.GetAttribute("crafter:index").Set(index)
            if order.text:
                prim.GetAttribute("crafter:text").Set(order.text)
            if instance:
                prim.GetRelationship("crafter:target").SetTargets([instance_path(instance)])
            if order.partner:
                prim.GetRelationship("crafter:partner").SetTargets([CAST_PATH.AppendChild(order.partner)])
            for attribute, value in (("role", order.role), ("action", order.action), ("pose", order.pose)):
                if value:
                    prim.GetAttribute(f"crafter:{attribute}").Set(value)
            if order.hold:
                prim.GetAttribute("crafter:hold").Set(True)
            if order.pace is not None:
                prim.GetAttribute("crafter:pace").Set(float(order.pace))
            if order.sentence is not None:
                prim.GetAttribute("crafter:sentence").Set(int(order.sentence))
            for relationship, pairs in (("after", order.after), ("together", order.together)):
                if pairs:
                    prim.GetRelationship(f"crafter:{relationship}").SetTargets(
                        [order_path(other, other_index) for other, other_index in pairs])
    return layer


def order_path(character: str, index: int) -> Sdf.Path:
    """Return the path of a character's order prim, ``/Shot/Orders/<Char>/Order_<NN>``."""
    return ORDERS_PATH.AppendChild(character).AppendChild(f"Order_{index:02d}")


def _order_pair(path: Sdf.Path) -> list:
    """Return ``[character, index]`` of an order prim path (inverse of ``order_path``)."""
    return [path.GetParentPath().name, int(path.name.rpartition("_")[2])]


def _authored(prim: Usd.Prim, name: str):
    """Return an attribute's authored value, or None where it has none (no schema fallback)."""
    attribute = prim.GetAttribute(name)
    return attribute.Get() if attribute and attribute.HasAuthoredValue() else None


def _pace(prim: Usd.Prim) -> float | None:
    """Return an order's pace as written (USD keeps it as a 32-bit float), or None."""
    pace = _authored(prim, "crafter:pace")
    return None if pace is None else round(float(pace), 4)


def read_orders(stage: Usd.Stage) -> dict:
    """Return the ``crafter-stage orders --json`` document from a composed stage."""
    root = stage.GetPrimAtPath(ORDERS_PATH)
    if not root:
        raise OrderError("has no /Shot/Orders; run `crafter-stage build`", stage.GetRootLayer().identifier)
    characters, genders = {}, {}
    for character in root.GetChildren():
        genders[character.GetName()] = character.GetAttribute("crafter:gender").Get()
        rows = []
        for prim in character.GetChildren():
            targets = prim.GetRelationship("crafter:target").GetTargets()
            partners = prim.GetRelationship("crafter:partner").GetTargets()
            target_prim = stage.GetPrimAtPath(targets[0]) if targets else None
            label = None
            if target_prim:
                labels = (target_prim.GetAttribute("semantics:labels:class").Get()
                          or target_prim.GetAttribute("semantics:labels:room").Get())
                label = str(labels[0]) if labels else target_prim.GetName().lower()
            rows.append({"kind": prim.GetAttribute("crafter:kind").Get(), "target": label,
                         "target_path": str(targets[0]) if targets else None,
                         "text": prim.GetAttribute("crafter:text").Get() or None,
                         "partner": partners[0].name if partners else None,
                         "role": prim.GetAttribute("crafter:role").Get() or None,
                         "action": prim.GetAttribute("crafter:action").Get() or None,
                         "pose": prim.GetAttribute("crafter:pose").Get() or None,
                         "hold": bool(prim.GetAttribute("crafter:hold").Get()),
                         "after": [_order_pair(p) for p in prim.GetRelationship("crafter:after").GetTargets()],
                         "together": [_order_pair(p) for p in prim.GetRelationship("crafter:together").GetTargets()],
                         "pace": _pace(prim), "sentence": _authored(prim, "crafter:sentence"),
                         "startFrame": prim.GetAttribute("crafter:startFrame").Get(),
                         "endFrame": prim.GetAttribute("crafter:endFrame").Get()})
        characters[character.GetName()] = rows
    return {"characters": characters,
            "repairs": [json.loads(r) for r in root.GetAttribute("crafter:repairs").Get() or []],
            "plot": root.GetAttribute("crafter:plot").Get(), "genders": genders}


def orders_for_scene(scene: str, plot: str, cast: dict[str, str], seed: int = 0, pad: str = "none") -> dict:
    """Return the orders document for a plot against a preset or scene file, without a shot.

    The draws match a shot built with the same seed and scene.
    """
    from pathlib import Path

    from pipeline.scene.importers import load_scene_file
    from pipeline.scene.presets import PRESETS, build_preset
    from pipeline.scene.rooms import one_room_places

    # A preset is one room (its places need no grids); a file's rooms are known once its scene is built.
    room = build_preset(scene) if scene in PRESETS else load_scene_file(Path(scene))
    labels = scene_labels(room.objects, one_room_places(room.objects, room.name) if scene in PRESETS else None)
    orders = make_orders(plot, cast, "offline", None, labels, seeded_rng(seed, "orders", "plot"), pad)
    return orders_json(orders, ground(orders, labels, lambda name, index: seeded_rng(seed, "orders", name, index)))


ORDERS = Module(name="orders", version="2", layer="orders.usda", strength=20, inputs=("scene",),
                params=orders_params, build=build_orders)
