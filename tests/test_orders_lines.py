"""`crafter-stage orders` says where a walk without a place goes: into the room, towards its middle (what the
motion does: generators.walk_in_goal), and to a random point only when the shot pads as upstream does (issue 13:
'Maya walks in.' printed 'walk to a random point' while she walked 2 m in)."""
from pipeline.cli import describe_order

ROW = {"kind": "walk", "target": None, "partner": None, "text": None, "role": None, "action": None, "pose": None,
       "hold": False, "after": [], "together": [], "pace": None, "sentence": 1}


def test_a_walk_without_a_place_walks_into_the_room():
    line = describe_order(ROW)
    assert "into the room" in line and "random" not in line, line


def test_a_padded_walk_goes_to_a_random_point():
    assert "random point" in describe_order(ROW, pad="upstream")
