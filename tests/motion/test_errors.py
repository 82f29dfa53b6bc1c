"""Bad input gives a MotionError naming the order, never a silent teleport."""
import dataclasses

import numpy as np
import pytest

from pipeline.errors import MotionError
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order

from bench.scenarios.presets import rng_factory


def test_unreachable_target_is_walked_toward_and_reported(body, grids):
    # Issue 15: when only a far point is reachable, go there and report a repair; don't fail.
    grid = grids("living_room")
    outside = dataclasses.replace(grid.object("Sofa"), bounds=np.array([[40.0, 40.0, 0.0], [41.0, 41.0, 1.0]]))
    motion, _ = animate_cast({"Jack": [(Order("walk", "sofa"), outside)]}, {"Jack": body}, grid, 30.0,
                             rng_factory)["Jack"]
    target = [check for check in motion.checks if check["kind"] == "target"][0]
    assert "/Shot/Scene/Sofa" in target["repair"] and target["gap_m"] > 1.5


def test_seat_without_free_approach(body, grids):
    grid = grids("living_room")
    sofa = grid.object("Sofa")
    walled = dataclasses.replace(sofa, affordance={**sofa.affordance, "facing": np.array([0.0, 1.0, 0.0])})
    orders = [(Order("walk", None), None), (Order("sit", "sofa"), walled)]
    with pytest.raises(MotionError, match="Jack order 1 \\(sit\\).*no free approach"):
        animate_cast({"Jack": orders}, {"Jack": body}, grid, 30.0, rng_factory)


def test_start_inside_furniture(body, grids):
    grid = grids("living_room")
    with pytest.raises(MotionError, match="Jack start.*inside furniture"):
        animate_cast({"Jack": [(Order("walk", None), None)]}, {"Jack": body}, grid, 30.0, rng_factory,
                     starts={"Jack": ((0.0, 2.0), 0.0)})
