"""Feet in seat transitions (issue 14 §3, issue 19's skate gate): sitting down, perching, standing
up, lying down and getting up never slide a foot on the floor. A foot that moves is lifted clear
first (its lowest marker more than 2 cm above its rest height); a foot on the floor stays put."""
import numpy as np
import pytest

from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.metrics.physical import FOOT_MARKERS_PER_FOOT, foot_thresholds, skate_speeds
from pipeline.motion.generators import grid_path, initial_state
from pipeline.motion.seat import perches, seat_motion, stand_up
from pipeline.motion.pose import rig_for
from pipeline.motion.types import concatenate

FPS = 30.0
#: The team's skate gate: p99 of contact speeds, cm/s.
SKATE_P99_CM_S = 2.0
#: A foot below this above its rest height counts as on the floor, metres; there it may move at most
#: ``PLANTED_CM_S``.
CLEAR_M = 0.02
PLANTED_CM_S = 2.0


def low_moving_steps(markers, thresholds, fps=FPS) -> np.ndarray:
    """Return (frame step, foot) pairs where a foot moves faster than ``PLANTED_CM_S`` while its lowest
    marker is within ``CLEAR_M`` of its rest height at either end of the step, (n, 2) int.

    ``markers`` (T, 67, 3) metres; ``thresholds`` (6,) from ``foot_thresholds``.
    """
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    above = (feet[:, :, 2] - thresholds).reshape(len(feet), -1, FOOT_MARKERS_PER_FOOT).min(axis=2)
    speed = np.linalg.norm(np.diff(feet[:, :, :2], axis=0), axis=-1) * fps * 100.0
    speed = speed.reshape(len(speed), -1, FOOT_MARKERS_PER_FOOT).max(axis=2)
    low = (above[:-1] < CLEAR_M) | (above[1:] < CLEAR_M)
    return np.argwhere(low & (speed > PLANTED_CM_S))


def _transitions(gender, preset, name, kind, grids):
    body = build_body(gender, 1 if gender == 0.0 else 2)
    grid = grids(preset)
    start = initial_state(body, grid, np.random.default_rng(3), "X")
    clips = seat_motion(body, grid, grid.object(name), kind, start, FPS, np.random.default_rng(1), f"X {kind}",
                        walk_path=lambda a, b: grid_path(grid, a, b, "X"))
    seated = clips[-1][1]
    up = stand_up(body, grid, seated.end_state, FPS, np.random.default_rng(2), "X stand")
    return body, grid, concatenate([seated, up]).markers(body)


@pytest.mark.parametrize("gender", [0.0, 1.0])
@pytest.mark.parametrize("preset, name, kind", [("living_room", "Sofa", "sit"), ("living_room", "Armchair", "sit"),
                                                ("bedroom", "Bed", "lie"), ("bedroom", "Bed", "sit"),
                                                ("cafe", "Chair_03", "sit")])
def test_seat_transitions_never_slide_a_foot(grids, gender, preset, name, kind):
    """Sit down (or perch, or lie down), hold, stand up (from a bed: get up first): no foot moves
    while on the floor, and the skate gate passes. The female body perches on the 0.65 m bed."""
    body, grid, markers = _transitions(gender, preset, name, kind, grids)
    thresholds = foot_thresholds(body)
    assert len(low_moving_steps(markers, thresholds)) == 0, low_moving_steps(markers, thresholds)[:10].tolist()
    speeds = skate_speeds(markers, thresholds, FPS)
    assert len(speeds) and np.percentile(speeds, 99) <= SKATE_P99_CM_S
    if (preset, name, kind, gender) == ("bedroom", "Bed", "sit", 1.0):
        assert perches(rig_for(body), grid.object(name).affordance["seat_height_m"])


def test_the_foot_check_sees_a_sliding_and_a_grazing_foot(body):
    """The check flags a flat foot sliding at 10 cm/s and one carried 1 cm above the floor (which
    the skate gate's 5 mm touch test lets pass), not one lifted 3 cm or standing still."""
    thresholds = foot_thresholds(body)
    frames = 20
    rest = np.repeat(body.marker_rest_positions[None].astype(np.float64), frames, axis=0)
    left = list(FOOT_MARKER_INDICES)[:FOOT_MARKERS_PER_FOOT]
    slide = np.arange(frames)[:, None] * (0.1 / FPS)
    for lift, flagged in ((0.0, True), (0.01, True), (0.03, False)):
        markers = rest.copy()
        markers[:, left, 0] += slide
        markers[:, left, 2] += lift
        assert (len(low_moving_steps(markers, thresholds)) > 0) == flagged, lift
    assert len(low_moving_steps(rest, thresholds)) == 0
    grazing = rest.copy()
    grazing[:, left, 0] += slide
    grazing[:, left, 2] += 0.01
    assert len(skate_speeds(grazing, thresholds, FPS)) == 2 * FOOT_MARKERS_PER_FOOT * (frames - 1) // 2
