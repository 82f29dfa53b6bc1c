"""A chair pushed in at a table is sat on from the side nearer the one who comes to it (issue 13, stage probe
s118: "Omar orders a coffee at the counter and then sits down at a table." walked from the counter round
Chair_04 to its far, south side: 5.27 m for a straight 2.03 m). No build: the cafe preset's grids."""
import numpy as np
import pytest

from bench.scenarios.presets import preset_grid
from pipeline.body.model import build_body
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order

#: "two characters who each just sit walk <= 2 m more than the straight distance" (issue 13), metres.
DETOUR_M = 2.0


@pytest.fixture(scope="module")
def grid():
    return preset_grid("cafe")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_from_the_counter_to_a_chair_at_a_table_the_near_side(grid, seed):
    chair = grid.object("Chair_04")
    orders = {"Omar": [(Order("start", "counter", pose="stand"), grid.object("Counter")),
                       (Order("walk", "chair"), chair), (Order("sit", "chair"), chair)]}
    rng = lambda c, i: np.random.default_rng([seed, sum(map(ord, c)), i + 1])  # noqa: E731
    motion, frames = animate_cast(orders, {"Omar": build_body(0.0, 0)}, grid, 30.0, rng)["Omar"]
    xy = motion.root_translation[frames[1][0]:frames[2][1], :2].astype(np.float64)
    walked = float(np.linalg.norm(np.diff(xy[::15], axis=0), axis=1).sum())
    straight = float(np.linalg.norm(xy[-1] - xy[0]))
    assert walked - straight <= DETOUR_M, (walked, straight, xy[0], xy[-1])
