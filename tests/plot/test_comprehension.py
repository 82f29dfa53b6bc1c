"""Regressions from real use: who is a character, what a target is, clause order."""

import pytest

from pipeline.errors import OrderError
from pipeline.plot.parser import parse_plot
from pipeline.plot.validate import check_valid, validate_and_repair


def orders_of(plot, labels, cast=None):
    orders = validate_and_repair(parse_plot(plot, cast or {}, labels), labels)
    assert check_valid(orders, labels) == []
    return orders


def keys(orders):
    return [(o.kind, o.target) for o in orders if o.kind != "interact"]


@pytest.mark.parametrize(
    "plot",
    [
        "The room is quiet. Rain falls outside.",
        "Morning comes. Sunlight fills the room.",
        "The door opens.",
        "Silence. Thunder rolls in the distance.",
    ],
)
def test_capitalised_common_nouns_are_not_names(nlp, scenes, plot):
    with pytest.raises(OrderError, match="the plot names nobody"):
        parse_plot(plot, {}, scenes["living_room"])


@pytest.mark.parametrize(
    "plot, genders",
    [
        ("Jack sits on the sofa. Amy walks to him and they hug.", {"Jack": "male", "Amy": "female"}),
        ("Mia walks to the window. Tom follows her.", {"Mia": "female", "Tom": "male"}),
        ("Priya walks in. Mateo waves at her and she waves back.", {"Priya": "female"}),
        ("Sam walks to the window. Later she sits on the sofa.", {"Sam": "female"}),
        ("Priya walks in. Sam follows her and hugs her. He smiles.", {"Priya": "female", "Sam": "male"}),
    ],
)
def test_real_names_and_pronoun_genders(nlp, scenes, plot, genders):
    found = parse_plot(plot, {}, scenes["living_room"]).genders
    assert set(genders) <= set(found)
    assert {name: found[name] for name in genders} == genders


def test_name_without_pronoun_falls_back_and_says_so(nlp, scenes):
    first = parse_plot("Oisin walks to the window.", {}, scenes["living_room"])
    assert first.genders == {"Oisin": "male"}
    assert [r.rule for r in first.repairs if r.character == "Oisin"] == ["gender-default"]
    assert parse_plot("Oisin walks to the window.", {}, scenes["living_room"]) == first


@pytest.mark.parametrize("plot, missing", [
    ("Jack sits on the grand piano.", "grand piano"),
    ("Jack sits on the trampoline.", "trampoline"),
    ("Jack walks to the fridge.", "fridge"),
])
def test_missing_target_is_an_error_listing_labels(nlp, scenes, plot, missing):
    with pytest.raises(OrderError) as error:
        parse_plot(plot, {}, scenes["living_room"])
    message = str(error.value)
    assert f"no '{missing}'" in message and "use one of: sofa, armchair" in message and "\n" not in message


@pytest.mark.parametrize("scene, plot, target", [
    ("living_room", "Jack sits on the couch.", "sofa"),
    ("living_room", "Jack walks over to the telly.", "tv"),
    ("bedroom", "Amy walks to the bedside table.", "nightstand"),
])
def test_synonym_targets(nlp, scenes, scene, plot, target):
    orders = orders_of(plot, scenes[scene])
    assert ("walk", target) in keys(next(iter(orders.characters.values())))


def test_sitting_without_an_object_is_recorded(nlp, scenes):
    orders = orders_of("Jack sits down.", scenes["living_room"])
    assert keys(orders.characters["Jack"])[-1] == ("sit", orders.characters["Jack"][-1].target)
    assert any(r.rule == "parser-seat" and "names nothing to sit on" in r.message for r in orders.repairs)


def test_sitting_where_one_stands_is_recorded(nlp, scenes):
    orders = orders_of("Jack walks to the sofa and sits down.", scenes["living_room"])
    assert keys(orders.characters["Jack"]) == [("walk", "sofa"), ("sit", "sofa")]
    assert any(r.rule == "parser-seat" and "where they are" in r.message for r in orders.repairs)


def test_verb_tagged_as_noun_still_acts(nlp, scenes):
    orders = orders_of("Olivia comes in, orders at the counter and sits at the table by the window.", scenes["cafe"])
    # she starts at the door (issue 13); ordering is no action we have, named as such
    assert keys(orders.characters["Olivia"])[:4] == [("start", "door"), ("walk", "counter"), ("act", "counter"),
                                                     ("walk", "chair")]
    assert orders.characters["Olivia"][2].action is None and "orders" in orders.characters["Olivia"][2].text


def test_progressive_relative_clause_holds_before_the_verb(nlp, scenes):
    orders = orders_of("Victor walks in, waves to Anna who is standing at the counter, and they hug.", scenes["cafe"])
    anna = [(o.kind, o.target or (o.text or "")[:20]) for o in orders.characters["Anna"]]
    counter = anna.index(("start", "counter"))  # she is there from the start (issue 13)
    wave = next(i for i, (kind, text) in enumerate(anna) if kind == "interact" and "wave" in text)
    assert counter < wave


def test_sitting_next_to_someone_takes_their_seat(nlp, scenes):
    orders = orders_of("Jack sits on the sofa. Amy walks in and sits down next to him.", scenes["living_room"])
    assert keys(orders.characters["Amy"])[-2:] == [("walk", "sofa"), ("sit", "sofa")]
