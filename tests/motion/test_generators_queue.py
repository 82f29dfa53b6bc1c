"""Two who come in by one door: the second follows the first in, it does not set off with her
(issue 13 staging, probe s35 'Mia comes in and sits on the sofa. Ben follows her in and sits on a
chair.': queued 0.85 m behind her, he set off on her frame and their pelvises came within 0.56 m
as she slowed inside the door)."""
import numpy as np
import pytest

from pipeline.body.model import build_body
from pipeline.motion.generators import QUEUE_LAG_S, START_APART_M, START_HOLD_S, queue_place
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order

from bench.scenarios.presets import preset_grid


def _object(grid, label):
    return next(obj for obj in grid.objects if obj.label == label)


@pytest.mark.parametrize("scene,seats", [("cafe", ("sofa", "chair")), ("living_room", ("sofa", "armchair"))])
def test_the_second_through_a_door_follows_the_first_in(scene, seats):
    grid = preset_grid(scene)
    door = _object(grid, "door")
    enter = Order("start", "door", text="comes in", action="enter", pose="stand")
    orders = {name: [(enter, door), (Order("walk", seat), _object(grid, seat)), (Order("sit", seat), _object(grid, seat))]
              for name, seat in zip(("Mia", "Ben"), seats)}
    bodies = {"Mia": build_body(1.0, 2), "Ben": build_body(0.0, 1)}
    for seed in range(2):
        rng = lambda c, i, s=seed: np.random.default_rng([s, sum(map(ord, c)), i + 1])  # noqa: E731
        cast = animate_cast(orders, bodies, grid, 30.0, rng)
        (mia, mia_frames), (ben, ben_frames) = cast["Mia"], cast["Ben"]
        assert queue_place(grid, door, mia.root_translation[0, :2]) == 0
        assert queue_place(grid, door, ben.root_translation[0, :2]) == 1
        # He sets off QUEUE_LAG_S after her, and never comes nearer to her than he stood in the queue.
        assert ben_frames[1][0] - mia_frames[1][0] == round((START_HOLD_S + QUEUE_LAG_S) * 30) - round(START_HOLD_S * 30)
        n = min(len(mia.root_translation), len(ben.root_translation))
        gap = np.linalg.norm(mia.root_translation[:n, :2] - ben.root_translation[:n, :2], axis=1)
        assert gap.min() >= START_APART_M - 1e-6, (seed, float(gap.min()), int(gap.argmin()))


def test_only_a_place_in_the_queue_outside_a_door_waits():
    grid = preset_grid("living_room")
    door, sofa = _object(grid, "door"), _object(grid, "sofa")
    assert queue_place(grid, sofa, np.zeros(2)) == 0  # no door
    assert queue_place(grid, door, np.asarray(door.bounds)[:, :2].mean(axis=0)) == 0  # in the doorway, not queued
