"""The validator: upstream repairs, interaction matching, errors, and a property test."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pipeline.errors import OrderError
from pipeline.plot.brackets import format_orders, parse_orders
from pipeline.plot.labels import SceneLabels, choose_instance
from pipeline.plot.orders import Order, OrderSet
from pipeline.plot.validate import check_valid, validate_and_repair

LABELS = SceneLabels({"sofa": ["Sofa"], "chair": ["Chair_01", "Chair_02"], "bed": ["Bed"], "door": ["Door"], "window": ["Window"]})
HUG = "the two people hug each other."


def repaired(text, pad="upstream"):
    """The paper's bracket lists under the paper's rules (pad upstream) unless told otherwise."""
    return validate_and_repair(parse_orders(text, LABELS), LABELS, use_embedding=False, pad=pad)


def test_stand_inserted_after_seat_before_walk_and_interaction():
    out = repaired(f"A: [sofa | sit | window | HHI: {HUG}]\nB: [None | door | HHI: {HUG}]")
    assert [o.kind for o in out.characters["A"]] == ["walk", "sit", "stand", "walk", "interact"]
    assert sum(r.rule == "stand-after-seat" for r in out.repairs) == 1


def test_walks_inserted_before_an_opening_interaction():
    out = repaired(f"A: [HHI: {HUG}]\nB: [door | HHI: {HUG}]")
    assert out.characters["A"][:2] == [Order("walk"), Order("walk")]
    assert out.characters["B"][:2] == [Order("walk"), Order("walk", "door")]
    # issue 13: without upstream padding nothing is added
    plain = repaired(f"A: [HHI: {HUG}]\nB: [door | HHI: {HUG}]", pad="none")
    assert [o.kind for o in plain.characters["A"]] == ["interact"]
    assert [o.kind for o in plain.characters["B"]] == ["walk", "interact"]


def test_seat_without_target_gets_one_and_stray_stand_dropped():
    out = repaired("A: [None | sit | stand | stand]")
    seat = LABELS.sittable()[0]
    assert out.characters["A"] == [Order("walk"), Order("walk", seat), Order("sit", seat), Order("stand", seat)]
    assert {r.rule for r in out.repairs} >= {"seat-target", "stand-without-seat"}


def test_interaction_texts_matched_and_names_removed():
    out = repaired("Amy: [None | door | HHI: Amy hugs Jack.]\nJack: [None | sofa | HHI: they hug]")
    amy, jack = out.characters["Amy"][-1], out.characters["Jack"][-1]
    assert amy.text == jack.text == "one person hugs the other person."
    assert (amy.partner, jack.partner) == ("Jack", "Amy")


def test_synonym_target_repaired():
    out = repaired("A: [couch | sit]")
    assert out.characters["A"][-2:] == [Order("walk", "sofa"), Order("sit", "sofa")]
    assert any(r.rule == "target-synonym" for r in out.repairs)


@pytest.mark.parametrize(
    "text, words",
    [
        (f"A: [None | door | HHI: {HUG}]\nB: [None | sofa]", "has 0 with A"),
        ("A: [None | grand piano]", "sofa, chair, bed, door, window"),
        (f"A: [None | door | HHI: {HUG}]\nB: [None | door | HHI: {HUG}]\nC: [None | door | HHI: {HUG}]", "three"),
        (f"A: [None | door | HHI: {HUG}]", "two characters"),
        ("A: [None | door | HHI: the two people sit down together]", "sitting"),
    ],
)
def test_unrepairable_raise_one_line(text, words):
    with pytest.raises(OrderError) as error:
        repaired(text)
    assert "\n" not in str(error.value)
    assert words in str(error.value) or words.replace("three", "cannot tell") in str(error.value)


def test_choose_instance_deterministic_and_seat_keeps_walk_instance():
    import numpy as np

    out = repaired("A: [chair | sit | stand]")
    picks = []
    for seed in (1, 1, 2):
        rng, previous, chosen = np.random.default_rng(seed), None, []
        for order in out.characters["A"]:
            _, previous = choose_instance(order, LABELS, rng, previous)
            chosen.append(previous)
        picks.append(chosen)
    assert picks[0] == picks[1]
    assert len({*picks[0][-3:]}) == 1 and picks[0][-1] in LABELS.instances["chair"]


ELEMENT = st.one_of(
    st.sampled_from(["None", "sofa", "chair", "bed", "door", "window", "couch", "sit", "lie", "stand", "smile"]),
    st.just(f"HHI: {HUG}"),
    st.just("HHI: one person waves at the other."),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(ELEMENT, max_size=12), st.lists(ELEMENT, max_size=12))
def test_property_random_lists_repair_to_valid_or_fail_clearly(first, second):
    text = f"Amy: [{' | '.join(first)}]\nJack: [{' | '.join(second)}]"
    try:
        out = repaired(text)
    except OrderError as error:
        assert "interaction" in str(error)
        return
    assert check_valid(out, LABELS, pad="upstream") == []
    again = validate_and_repair(parse_orders(format_orders(out), LABELS), LABELS, use_embedding=False, pad="upstream")
    assert again.characters == out.characters


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.builds(
            Order,
            st.sampled_from(["walk", "sit", "lie", "stand", "interact", "jump"]),
            st.sampled_from([None, "sofa", "bed", "chair", "door"]),
            st.sampled_from([None, HUG]),
        ),
        max_size=10,
    ),
)
def test_property_single_character_orders(orders):
    try:
        out = validate_and_repair(OrderSet({"Amy": orders}), LABELS, use_embedding=False, pad="upstream")
    except OrderError as error:
        assert "two characters" in str(error) or "interaction" in str(error)
        return
    assert check_valid(out, LABELS, pad="upstream") == []


def test_described_interactions_are_named_or_reported(scenes):
    """Bracket orders describe interactions in words: a clear description names the library
    action (with a repair line), an action the library lacks stays unnamed and is reported."""
    from pipeline.plot.module import make_orders

    text = ("Jack: [sofa | HHI: the two people embrace each other in a hug. | HHI: one person juggles balls for the other.]\n"
            "Amy: [door | HHI: the two people embrace each other in a hug. | HHI: one person juggles balls for the other.]")
    orders = make_orders("", {"Jack": "male", "Amy": "female"}, "brackets", text, scenes["living_room"],
                         np.random.default_rng(0))
    for name in ("Jack", "Amy"):
        actions = [o.action for o in orders.characters[name] if o.kind == "interact"]
        assert actions == ["hug", None], (name, actions)
    rules = [(r.character, r.rule) for r in orders.repairs if r.rule in ("described-interaction", "unknown-action")]
    assert sorted(rules) == [("Amy", "described-interaction"), ("Amy", "unknown-action"),
                             ("Jack", "described-interaction"), ("Jack", "unknown-action")]
    unknown = next(r.message for r in orders.repairs if r.rule == "unknown-action")
    assert "juggles balls" in unknown and "closest:" in unknown
