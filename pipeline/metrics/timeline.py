"""The physical metrics frame by frame and order by order, for review's timeline.

``check`` reports one number per character and metric; a reviewer needs to know *when*: the
frames where each metric is worst, and each order's own figures. The series here are the same
measures as :mod:`pipeline.metrics.physical` computes for the shot (their per-frame variants),
so an order's means over its frames and the shot's figures are one definition. Like the shot's
figures they are taken at every authored time sample (``times``), which the augment layers may
put between frames.
"""
from __future__ import annotations

import itertools

import numpy as np
from pxr import Usd

from pipeline.body.skinning import skin
from pipeline.metrics.physical import (HHP_STRIDE, foot_penetration_frames, foot_sliding_frames, foot_thresholds,
                                       frame_penetration, scene_penetration_frames, skate_contact)

#: Per-frame series, each (T,) float64: FS (m²/frame², the step into the frame), the fastest
#: foot marker in contact (cm/s), FP (metres), HSP (markers inside the scene).
SERIES = ("FS", "skate_cm_s", "FP", "HSP")


def character_series(motion, body, world: np.ndarray, scene) -> dict[str, np.ndarray]:
    """Return one character's :data:`SERIES`, each (T,) float64 (frame 0's step terms are 0);
    ``world`` (T, J, 4, 4) is ``motion.world(body)``."""
    markers = skin(body, world, "markers")
    thresholds = foot_thresholds(body)
    speed, contact = skate_contact(markers, thresholds, motion.fps)
    step_terms = {"FS": foot_sliding_frames(markers, thresholds),
                  "skate_cm_s": np.where(contact, speed, 0.0).max(axis=1, initial=0.0)}
    series = {key: np.concatenate([[0.0], values]) for key, values in step_terms.items()}
    series["FP"] = foot_penetration_frames(markers, thresholds)
    series["HSP"] = scene_penetration_frames(markers, scene.sdf).astype(np.float64)
    return series


def pair_series(worlds: dict, bodies: dict, times: dict, stride: int = HHP_STRIDE // 5) -> dict:
    """Return HHP through the shot for every pair, ``{"A+B": (times (n,), scores (n,) m²)}``.

    ``worlds``: {character: (T, J, 4, 4) world joint transforms}. Scored at the time codes both
    characters have a sample at, every ``stride``-th of them,
    and held in between (HHP itself samples every ``HHP_STRIDE`` frames).
    """
    proxies = {name: skin(bodies[name], worlds[name], "proxy") for name in worlds}
    pairs = {}
    for a, b in itertools.combinations(sorted(worlds), 2):
        common, index_a, index_b = np.intersect1d(times[a], times[b], return_indices=True)
        sampled = np.arange(0, len(common), stride)
        scores = frame_penetration(proxies[a][index_a[sampled]], bodies[a].proxy_faces,
                                   proxies[b][index_b[sampled]], bodies[b].proxy_faces)
        pairs[f"{a}+{b}"] = (common, np.repeat(scores, stride)[:len(common)])
    return pairs


def worst(series: np.ndarray, times: np.ndarray) -> dict | None:
    """Return ``{"frame", "value"}`` of a series' maximum (frame: its time code), or None where it is 0."""
    if not len(series) or series.max() <= 0:
        return None
    index = int(np.argmax(series))
    return {"frame": float(times[index]), "value": float(series[index])}


def order_figures(series: dict[str, np.ndarray], times: np.ndarray, pairs: dict, name: str, row: dict) -> dict:
    """Return one order's figures over its frames ``[startFrame, endFrame]``.

    Returns
    -------
    dict
        ``FS``, ``FP``, ``HSP`` (means over the order's frames, as the shot figures are over the
        shot's), ``skate_max_cm_s``, ``HHP_max`` (interactions: the pair's worst sampled frame),
        ``worst`` ({metric: {frame, value}} within the order); empty when the order has no frames.
    """
    if row.get("startFrame") is None or row.get("endFrame") is None or row["startFrame"] < 0:
        return {}  # not played (-1 is the schema's "not built")
    inside = (times >= row["startFrame"]) & (times <= row["endFrame"])
    if not inside.any():
        return {}
    part = {key: values[inside] for key, values in series.items()}
    figures = {key: float(part[key].mean()) for key in ("FS", "FP", "HSP")}
    figures["skate_max_cm_s"] = float(part["skate_cm_s"].max())
    figures["worst"] = {key: found for key, values in part.items() if (found := worst(values, times[inside]))}
    partner = row.get("partner")
    key = "+".join(sorted((name, partner or "")))
    if row["kind"] == "interact" and key in pairs:
        pair_times, hhp = pairs[key]
        during = (pair_times >= row["startFrame"]) & (pair_times <= row["endFrame"])
        figures["HHP_max"] = float(hhp[during].max(initial=0.0))
    return figures


def shot_timeline(stage: Usd.Stage, orders: dict[str, list[dict]]) -> dict:
    """Return the composed stage's metric timeline.

    Parameters
    ----------
    stage : Usd.Stage
        A built shot (cast, motion and orders composed).
    orders : dict of str to list of dict
        ``read_orders(stage)["characters"]``: each row's ``startFrame``/``endFrame``.

    Returns
    -------
    dict
        ``times`` {character or pair: [time code per sample]}; ``series`` {character: {metric: [value per frame, 5 digits]}} and
        {pair: {"HHP": [...]}};
        ``worst`` {character or pair: {metric: {frame, value}}}; ``orders`` {character: [figures
        per order, :func:`order_figures`]}.
    """
    from pipeline.metrics.stage import stage_animations
    from pipeline.scene.load import load_scene_grid
    from pipeline.usdio.skel import read_bodies

    bodies = read_bodies(stage)
    animations = stage_animations(stage, bodies)
    motions = {name: motion for name, (motion, _) in animations.items()}
    times = {name: times for name, (_, times) in animations.items()}
    scene = load_scene_grid(stage)
    worlds = {name: motion.world(bodies[name]) for name, motion in motions.items()}
    series = {name: character_series(motions[name], bodies[name], worlds[name], scene) for name in sorted(motions)}
    pairs = pair_series(worlds, bodies, times)
    timeline = {"times": {}, "series": {}, "worst": {}, "orders": {}}
    rows = [(name, values, times[name]) for name, values in series.items()]
    rows += [(pair, {"HHP": hhp}, pair_times) for pair, (pair_times, hhp) in pairs.items()]
    for name, values, sample_times in rows:
        timeline["times"][name] = sample_times.tolist()
        timeline["series"][name] = {key: [float(f"{x:.5g}") for x in v] for key, v in values.items()}
        timeline["worst"][name] = {key: found for key, v in values.items() if (found := worst(v, sample_times))}
    for name, order_rows in orders.items():
        if name in series:
            timeline["orders"][name] = [order_figures(series[name], times[name], pairs, name, row)
                                        for row in order_rows]
    return timeline
