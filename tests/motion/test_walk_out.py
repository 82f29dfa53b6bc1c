"""A walking act to the door the character then leaves by is one walk out (issue 13, stage probe s119: "Jack
sits in the armchair for a while, then gets up and storms out." stormed fast to the door and stopped, then
the leave's own 1.46 m through the doorway peaked at 1.04 m/s from a standstill). No build: the living-room
preset's grids."""
import numpy as np
import pytest

from bench.scenarios.presets import preset_grid
from pipeline.body.model import build_body
from pipeline.motion.act import STORM_SPEED_MPS
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order

FPS = 30.0
#: Sampling of the pelvis path for speeds, seconds (``pipeline.metrics.fidelity.PATH_SAMPLE_S``).
SAMPLE_S = 0.5
#: The ordinary walk's fastest cruise, m/s, and the "fast" pace's margin over it (``pipeline.metrics.fidelity``).
ORDINARY_FAST_MPS, MARGIN = 1.37, 0.0


@pytest.fixture(scope="module")
def grid():
    return preset_grid("living_room")


def _rng(character, index):
    return np.random.default_rng([0, sum(map(ord, character)), index + 1])


def _speeds(root, first, last):
    step = int(round(SAMPLE_S * FPS))
    xy = root[first:last, :2][::step]
    return np.linalg.norm(np.diff(xy, axis=0), axis=1) / SAMPLE_S


def _storm(grid, leave_after=()):
    door = grid.object("Door")
    orders = {"Jack": [(Order("start", "armchair", pose="stand"), grid.object("Armchair")),
                       (Order("act", "door", "storms out", action="storm_off"), door),
                       (Order("leave", "door", pace=1.5, after=leave_after), door)]}
    if leave_after:
        orders["Amy"] = [(Order("start", "window", pose="stand"), grid.object("Window")),
                         (Order("stay", None), None)]
    motion, frames = animate_cast(orders, {"Jack": build_body(0.0, 0), **({"Amy": build_body(1.0, 2)} if leave_after
                                                                         else {})}, grid, FPS, _rng)["Jack"]
    return motion, frames


def test_one_who_storms_out_walks_out_fast_without_stopping_at_the_door(grid):
    motion, frames = _storm(grid)
    (act_first, act_last), (leave_first, leave_last) = frames[1], frames[2]
    assert act_last == leave_first
    leave = _speeds(motion.root_translation, leave_first, leave_last)
    assert leave.max() > ORDINARY_FAST_MPS  # on main 611dd99: 1.04 m/s from a standstill at the door
    # No stop between: the pelvis keeps walking across the hand-over (a frame's step either side).
    steps = np.linalg.norm(np.diff(motion.root_translation[act_last - 3:act_last + 3, :2], axis=0), axis=1) * FPS
    assert steps.min() > 0.5 * STORM_SPEED_MPS
    assert _speeds(motion.root_translation, act_first, act_last).max() > ORDINARY_FAST_MPS


def test_a_leave_that_waits_on_someone_still_starts_from_the_door(grid):
    """A leave told to wait ('after' another's order) cannot go on from a walk in its stride: the storm stops
    at the door as before."""
    motion, frames = _storm(grid, leave_after=(("Amy", 1),))
    act_last = frames[1][1]
    steps = np.linalg.norm(np.diff(motion.root_translation[act_last - 3:act_last, :2], axis=0), axis=1) * FPS
    assert steps.min() < 0.2
