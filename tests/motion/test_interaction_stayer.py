"""In a mutual interaction, one who keeps its place stays there while the other walks up (issue 13): one the
plot holds ("waits by the window the whole time" beside "comes in and hugs her", stage probes s112, s114), and
one walked over to ("Carl walks over to them and shakes Ben's hand", stage probe s123). No build: the
living-room preset's grids."""
import numpy as np
import pytest

from bench.scenarios.presets import preset_grid
from pipeline.body.model import build_body
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order

#: The one who keeps its place steps round to face the other at most this far from where it stood, metres.
HELD_STEP_M = 0.3


@pytest.fixture(scope="module")
def grid():
    return preset_grid("living_room")


def _rng(character, index):
    return np.random.default_rng([0, sum(map(ord, character)), index + 1])


@pytest.mark.parametrize("action, text", [("hug", "comes in and hugs her"), ("talk", "walks up and talks to her")])
def test_one_who_stays_by_the_window_keeps_it_while_the_other_comes_to_her(grid, action, text):
    """'Amy waits by the window the whole time. Jack comes in and hugs her.' On main 611dd99 (motion v84) she
    walked 1.06 m (hug) / 0.72 m (talk) towards a meeting point halfway; now he comes to her."""
    orders = {"Amy": [(Order("start", "window", pose="stand"), grid.object("Window")), (Order("stay", None, hold=True), None),
                      (Order("interact", None, text, "Jack", role="mutual", action=action), None)],
              "Jack": [(Order("start", "door", text="comes in", action="enter", pose="stand"), grid.object("Door")),
                       (Order("interact", None, text, "Amy", role="mutual", action=action), None)]}
    cast = animate_cast(orders, {"Amy": build_body(1.0, 2), "Jack": build_body(0.0, 0)}, grid, 30.0, _rng)
    amy, jack = (cast[name][0].root_translation[:, :2] for name in ("Amy", "Jack"))
    assert float(np.linalg.norm(amy - amy[0], axis=1).max()) <= HELD_STEP_M
    assert float(np.linalg.norm(jack[-1] - amy[-1])) <= 1.2
    assert float(np.linalg.norm(jack[0] - amy[0])) >= 3.0  # he came from the door


def test_one_walked_over_to_keeps_her_place_while_he_comes_on_to_her(grid):
    """'Amy stands at the window and Leo by the bookshelf. Jack comes in, walks over to them and shakes Amy's
    hand.' His walk goes to Leo (the parser's partner of 'them'); on main 611dd99 Amy then walked towards a
    meeting point halfway to him. Now he comes on to her, and she keeps her place."""
    shake = "the two people greet each other by shaking hands."
    orders = {"Amy": [(Order("start", "window", pose="stand"), grid.object("Window")),
                      (Order("interact", None, shake, "Jack", role="mutual", action="handshake"), None)],
              "Leo": [(Order("start", "armchair", pose="stand"), grid.object("Armchair"))],
              "Jack": [(Order("start", "door", text="comes in", action="enter", pose="stand"), grid.object("Door")),
                       (Order("walk", None, partner="Leo"), None),
                       (Order("interact", None, shake, "Amy", role="mutual", action="handshake"), None)]}
    bodies = {"Amy": build_body(1.0, 2), "Leo": build_body(0.0, 1), "Jack": build_body(0.0, 0)}
    cast = animate_cast(orders, bodies, grid, 30.0, _rng)
    amy, jack = (cast[name][0].root_translation[:, :2] for name in ("Amy", "Jack"))
    assert float(np.linalg.norm(amy - amy[0], axis=1).max()) <= HELD_STEP_M
    assert float(np.linalg.norm(jack[-1] - amy[-1])) <= 1.2
