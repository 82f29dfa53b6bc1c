"""Session-3 contract: ``Order.pace`` from the writer's verbs and adverbs, ``Order.sentence`` from the plot."""

import pytest

from pipeline.errors import OrderError
from pipeline.plot.brackets import format_orders, parse_orders
from pipeline.plot.lexicon import MOTION, PACE_VERBS, STEALTH
from pipeline.plot.orders import Order, OrderSet
from pipeline.plot.parser import parse_plot
from pipeline.plot.validate import check_valid, validate_and_repair


def _orders(plot, labels):
    return validate_and_repair(parse_plot(plot, {}, labels), labels).characters


def _walks(orders):
    return [(o.kind, o.target, o.pace) for o in orders if o.kind in ("walk", "leave")]


@pytest.mark.parametrize("plot, expected", [
    ("Jack runs to the door.", [("walk", "door", 2.0)]),
    ("Amy strolls over to the window.", [("walk", "window", 0.75)]),
    ("Tom walks slowly to the sofa and sits down.", [("walk", "sofa", 0.7)]),
    ("Mia rushes in and sits on the sofa.", [("walk", "sofa", 1.5)]),
    ("Jack tiptoes out of the room.", [("leave", "door", 0.5)]),
    ("Amy leaves in a hurry.", [("leave", "door", 1.5)]),
    ("Tom quickly walks to the TV.", [("walk", "tv", 1.5)]),
    ("Amy walks to the door.", [("walk", "door", None)]),
])
def test_pace_from_verb_and_adverb(plot, expected, scenes):
    (orders,) = _orders(plot, scenes["living_room"]).values()
    assert _walks(orders) == expected
    assert all(o.pace is None for o in orders if o.kind not in ("walk", "leave"))


def test_very_strengthens_and_other_verbs_keep_no_pace(scenes):
    (slow,) = _orders("Jack walks very slowly to the window.", scenes["living_room"]).values()
    assert 0.5 < slow[-1].pace < 0.7
    # "runs to Amy and hugs her": only the walk is fast, the hug has no pace
    orders = _orders("Jack runs to Amy and hugs her.", scenes["living_room"])
    assert all(o.pace is None for rows in orders.values() for o in rows if o.kind == "interact")


def test_pace_verbs_are_motion_verbs():
    """A pace verb makes a walk only if the parser reads it as one."""
    assert set(PACE_VERBS) <= MOTION | STEALTH


def test_sentence_of_every_order(scenes):
    orders = _orders("Jack sits on the sofa. Amy walks in from the door. Then they hug.", scenes["living_room"])
    jack, amy = orders["Jack"], orders["Amy"]
    assert [(o.kind, o.sentence) for o in jack] == [("walk", 0), ("sit", 0), ("stand", 2), ("interact", 2)]
    # the walk in becomes the walk to the hug, which sentence 2 says
    assert [(o.kind, o.sentence) for o in amy] == [("start", 1), ("interact", 2)]


def test_validator_repairs_and_rejects_pace(scenes):
    labels = scenes["living_room"]
    stray = OrderSet({"Jack": [Order("walk", "sofa", sentence=0), Order("sit", "sofa", pace=2.0, sentence=0)]},
                     genders={"Jack": "male"})
    repaired = validate_and_repair(stray, labels)
    assert repaired.characters["Jack"][1].pace is None
    assert any(r.rule == "stray-pace" for r in repaired.repairs)
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(OrderError, match="no walking speed"):
            validate_and_repair(OrderSet({"Jack": [Order("walk", "sofa", pace=bad)]}, genders={"Jack": "male"}),
                                labels)
    broken = OrderSet({"Jack": [Order("stay", pace=1.5)]}, genders={"Jack": "male"})
    assert any("pace" in problem for problem in check_valid(broken, labels))


def test_brackets_carry_pace(scenes):
    labels = scenes["living_room"]
    orders = parse_orders("Jack: [door (pace 2) | LEAVE (pace 0.5) (after Amy 0)]\nAmy: [sofa]", labels)
    assert orders.characters["Jack"] == [Order("walk", "door", pace=2.0),
                                         Order("leave", "door", pace=0.5, after=(("Amy", 0),))]
    assert format_orders(orders).splitlines()[0] == "Jack: [door (pace 2) | LEAVE through door (pace 0.5) (after Amy 0)]"
