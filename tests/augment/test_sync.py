"""sync on two walkers whose interaction clips start on different frames."""
from __future__ import annotations

import numpy as np

from pipeline.augment.sync import SEAM_SPEED_RATIO, seam_ratio, synchronise
from pipeline.augment.timeline import Timeline
from pipeline.motion.types import Segment
from pipeline.seeding import seeded_rng
from tests.augment.test_collision import FPS, _grid, _walker

HOLD = 40


def _with_interaction(walker: Timeline, partner: str) -> Timeline:
    """The walk, then a 40-frame 'interaction' clip holding the last pose."""
    frames = walker.frames
    rotations = np.concatenate([walker.rotations, np.repeat(walker.rotations[-1:], HOLD, axis=0)])
    root = np.concatenate([walker.root, np.repeat(walker.root[-1:], HOLD, axis=0)])
    orders = walker.orders + [{"kind": "interact", "partner": partner, "text": "they shake hands"}]
    return Timeline(walker.name, rotations, root, walker.segments + [Segment(1, "interaction", frames, frames + HOLD)],
                    orders, walker.order_frames + [[frames, frames + HOLD]], [{"kind": "goal", "frame": frames - 1, "xy": [0, 0]}])


def test_early_partner_lingers_and_seams_blend(bodies):
    timelines = {"A": _with_interaction(_walker("A", bodies["A"], (-1.0, 0.0), (-0.6, 0.0)), "B"),
                 "B": _with_interaction(_walker("B", bodies["B"], (2.5, 2.0), (0.6, 0.0)), "A")}
    synced, report = synchronise(timelines, bodies, FPS, lambda n, i: seeded_rng(0, "sync", n, i), _grid(7.0))
    a, b = synced["A"], synced["B"]
    assert a.interaction_span(1)[0] == b.interaction_span(1)[0]
    assert a.order_frames[0][1] == a.interaction_span(1)[0]
    assert a.checks[0]["frame"] == timelines["A"].checks[0]["frame"]
    linger = next(s for s in a.segments if s.generator == "linger")
    assert report["lingers"][0]["character"] == "A"
    # not frozen: the root sways or steps and the joints keep moving
    root = a.root[linger.start:linger.end]
    moving = np.abs(np.diff(a.rotations[linger.start:linger.end], axis=0)).max(axis=(1, 2)) > 1e-5
    assert np.ptp(root[:, :2], axis=0).max() > 0.01 and moving.mean() > 0.9
    for name, timeline in synced.items():
        segments = sorted(timeline.segments, key=lambda s: s.start)
        windows = {seam["frame"]: seam["window"] for seam in report["seams"][name]}
        for before, after in zip(segments, segments[1:]):
            ratio = seam_ratio(timeline.rotations, FPS, (before.start, before.end), (after.start, after.end),
                               windows[after.start])
            assert ratio <= SEAM_SPEED_RATIO, (name, after.start, ratio)


def test_orders_wait_for_their_after_and_together_links(bodies):
    a = _walker("A", bodies["A"], (-1.0, 0.0), (-0.6, 0.0))
    b = _walker("B", bodies["B"], (2.5, 2.0), (0.6, 0.0))
    # B's walk must start after A's walk ends.
    b.orders[0] = {**b.orders[0], "after": [["A", 0]]}
    synced, report = synchronise({"A": a, "B": b}, bodies, FPS, lambda n, i: seeded_rng(0, "sync", n, i), _grid(7.0))
    assert synced["B"].order_frames[0][0] >= synced["A"].order_frames[0][1]
    wait = next(s for s in synced["B"].segments if s.generator == "linger")
    assert (wait.start, wait.end) == (0, synced["B"].order_frames[0][0])
    # the wait stands still where the walk begins: no jump into the walk
    assert np.linalg.norm(np.diff(synced["B"].root[:wait.end + 2, :2], axis=0), axis=1).max() < 0.05
    assert report["lingers"] == [{"character": "B", "order": 0, "at": 0, "frames": a.order_frames[0][1]}]
    # together: the earlier of the two waits for the later
    late = _walker("B", bodies["B"], (2.5, 2.0), (0.6, 0.0))
    late = late.insert(0, np.repeat(late.rotations[:1], 30, axis=0), np.repeat(late.root[:1], 30, axis=0), "idle",
                       prolong=False)
    a.orders[0] = {**a.orders[0], "together": [["B", 0]]}
    synced, _ = synchronise({"A": a, "B": late}, bodies, FPS, lambda n, i: seeded_rng(0, "sync", n, i), _grid(7.0))
    assert synced["A"].order_frames[0][0] == synced["B"].order_frames[0][0] == 30
