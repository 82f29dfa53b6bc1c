"""Where characters stand at frame 0: never in one another (issue 15: both started 0.15 m apart
beside the one object their first orders named, HHP 0.3-0.4 until they walked apart)."""
import numpy as np
import pytest

from pipeline.body.model import build_body
from pipeline.motion.generators import START_APART_M, Task, opening_state
from pipeline.plot.orders import Order

from bench.scenarios.presets import preset_grid


@pytest.mark.parametrize("label", ["tv", "plant", "sofa"])
def test_two_characters_going_to_one_object_start_apart(label):
    grid = preset_grid("living_room")
    target = next(o for o in grid.objects if o.label == label)
    body = build_body(0.0, 1)
    starts = []
    for name in ("Amy", "Jack", "Lena"):
        tasks = [Task(Order("walk", label), 0, name, target, 30.0, first=True)]
        # One seed for all: unaware of each other they would draw the very same spot.
        state = opening_state(body, grid, np.random.default_rng(3), tasks, tuple(starts))
        starts.append(state.xy)
    gaps = [np.linalg.norm(a - b) for k, a in enumerate(starts) for b in starts[k + 1:]]
    assert min(gaps) >= START_APART_M - 1e-9
    alone = opening_state(body, grid, np.random.default_rng(3), tasks)
    assert np.allclose(alone.xy, starts[0])  # the first character's spot is the one it always had
