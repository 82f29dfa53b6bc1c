"""sync, collision, feet and hands in the graph: muting each layer, goldens, acceptance on the paper shot."""
from __future__ import annotations

import json

import numpy as np
import pytest
from pxr import Sdf, Usd

from pipeline.augment.hands import hand_rig, hand_rotations, relaxed_shapes
from pipeline.augment.sync import SEAM_SPEED_RATIO, seam_ratio
from pipeline.augment.timeline import interactions, read_timelines
from pipeline.cli import main
from pipeline.seeding import seeded_rng
from pipeline.usdio.skel import read_animation
from tests.conftest import PAPER_PLOT, composed_without

AUGMENT = ("sync", "collision", "feet", "hands")
GOLDEN_STRIDE = 30


@pytest.fixture(scope="module")
def shot(tmp_path_factory):
    """The paper's plot on the living room, built through feet and hands."""
    path = tmp_path_factory.mktemp("augment") / "shot.usda"
    assert main(["new", str(path), "--scene", "living_room", "--plot", PAPER_PLOT, "--cast", "Jack:male,Amy:female"]) == 0
    assert main(["build", str(path), "--only", "scene,orders,cast,motion,sync,collision,feet,hands"]) == 0
    return path


def _layers(shot):
    return shot.with_name(shot.stem + ".layers")


def _muted(shot, modules) -> Usd.Stage:
    stage = Usd.Stage.Open(str(shot))
    for module in modules:
        stage.MuteLayer(str((_layers(shot) / f"{module}.usda").resolve()))
    return stage


def _own_arrays(shot, module, name):
    """What a module itself wrote for a character, read from its asset alone."""
    asset = Usd.Stage.Open(str(_layers(shot) / module / f"{name}.usdc"))
    attribute = asset.GetPrimAtPath(f"/Shot/Cast/{name}/Anim").GetAttribute("rotations")
    times = attribute.GetTimeSamples()
    return np.stack([np.array(attribute.Get(t)) for t in times]), times


@pytest.mark.parametrize("level", range(len(AUGMENT)))
def test_muting_shows_the_module_below(shot, level):
    """Muting a layer (and those above it) shows exactly what the module below wrote."""
    muted = _muted(shot, AUGMENT[level:])
    below = AUGMENT[level - 1] if level else None
    order_layer = Sdf.Layer.FindOrOpen(str(_layers(shot) / f"{below or 'motion'}.usda"))
    for name in ("Amy", "Jack"):
        rotations, _, times = read_animation(muted, name)
        if below:
            own, own_times = _own_arrays(shot, below, name)
            assert list(times) == list(own_times)
            assert np.array_equal(rotations[..., [1, 2, 3, 0]], own)
        else:
            timeline = Usd.Stage.Open(str(_layers(shot) / "motion" / f"{name}.usda"))
            assert times[-1] == timeline.GetEndTimeCode()
        for k, order in enumerate(muted.GetPrimAtPath(f"/Shot/Orders/{name}").GetChildren()):
            spec = order_layer.GetPrimAtPath(f"/Shot/Orders/{name}/Order_{k:02d}")
            assert order.GetAttribute("crafter:startFrame").Get() == spec.attributes["crafter:startFrame"].default
            assert order.GetAttribute("crafter:endFrame").Get() == spec.attributes["crafter:endFrame"].default
    # the full stack differs from the muted one: the layer does something
    top = AUGMENT[level]
    if top != "collision":
        full = Usd.Stage.Open(str(shot))
        assert not np.array_equal(read_animation(full, "Amy")[0][:len(rotations)], read_animation(muted, "Amy")[0][:len(rotations)])


def _golden_layer(shot, module) -> Sdf.Layer:
    """A module's arrays every ``GOLDEN_STRIDE`` frames plus its order records, as one layer."""
    out = Sdf.Layer.CreateAnonymous(".usda")
    for name in ("Amy", "Jack"):
        asset = Sdf.Layer.FindOrOpen(str(_layers(shot) / module / f"{name}.usdc"))
        path = f"/Shot/Cast/{name}/Anim"
        Sdf.CreatePrimInLayer(out, path)
        Sdf.CopySpec(asset, path, out, path)
        for attribute in out.GetPrimAtPath(path).attributes:
            for time in out.ListTimeSamplesForPath(attribute.path):
                if int(time) % GOLDEN_STRIDE:
                    out.EraseTimeSample(attribute.path, time)
    layer = Sdf.Layer.FindOrOpen(str(_layers(shot) / f"{module}.usda"))
    Sdf.CreatePrimInLayer(out, "/Shot/Orders")
    Sdf.CopySpec(layer, "/Shot/Orders", out, "/Shot/Orders")
    return out


@pytest.mark.parametrize("module", AUGMENT)
def test_golden(shot, module, golden):
    golden(_golden_layer(shot, module), f"augment_{module}_living_room", tolerance=1e-4)


def test_sync_acceptance(shot):
    """Seam speeds within 1.5x the clips' own peaks; partners start every interaction together."""
    stage = _muted(shot, ("collision", "feet", "hands"))
    timelines = read_timelines(stage)
    records = [json.loads(line) for line in stage.GetPrimAtPath("/Shot/Orders").GetAttribute("crafter:sync").Get()]
    windows = {(r["character"], r["frame"]): r["window"] for r in records if r["kind"] == "seam"}
    ratios = []
    for name, timeline in timelines.items():
        segments = sorted(timeline.segments, key=lambda s: s.start)
        for before, after in zip(segments, segments[1:]):
            ratio = seam_ratio(timeline.rotations, 30.0, (before.start, before.end), (after.start, after.end),
                               windows[(name, after.start)])
            ratios.append(ratio)
            assert ratio <= SEAM_SPEED_RATIO, (name, after.start, ratio)
    assert ratios
    pairs = interactions(timelines)
    assert pairs
    for pair in pairs:
        start_a = timelines[pair.a].interaction_span(pair.order_a)[0]
        start_b = timelines[pair.b].interaction_span(pair.order_b)[0]
        assert start_a == start_b


def test_hands_acceptance(shot):
    """Every interaction frame has retrieved, non-default fingers; the pose and similarity are recorded."""
    from pipeline.usdio.skel import read_bodies

    stage = Usd.Stage.Open(str(shot))
    timelines = read_timelines(stage)
    bodies = read_bodies(stage)
    for pair in interactions(timelines):
        for name, order in ((pair.a, pair.order_a), (pair.b, pair.order_b)):
            prim = stage.GetPrimAtPath(f"/Shot/Orders/{name}/Order_{order:02d}")
            assert prim.GetAttribute("crafter:handPose").Get() == "embrace"
            assert prim.GetAttribute("crafter:handPoseSimilarity").Get() > 0.5
            timeline, body = timelines[name], bodies[name]
            joints = hand_rig(body).joints.reshape(-1)
            default = hand_rotations(body, relaxed_shapes(timeline.frames, 30.0, seeded_rng(0, "hands", name)))
            default = default.reshape(timeline.frames, -1, 4)
            start, end = timeline.interaction_span(order)
            dot = np.abs(np.sum(timeline.rotations[start:end, joints] * default[start:end], axis=-1))
            assert (2 * np.arccos(np.clip(dot, 0, 1))).max(axis=1).min() > 1e-3
            outside = np.ones(timeline.frames, bool)
            outside[start:end] = False
            dot = np.abs(np.sum(timeline.rotations[outside][:, joints] * default[outside], axis=-1))
            assert dot.min() > 1 - 1e-6
