"""Parser rules of session 3: helped up from a seat, hyphenated verbs, "does" + a thing, and the
other gaps of session 2's notes, parsed for real and validated."""

import pytest

from pipeline.motion.interaction_library import LIBRARY
from pipeline.motion.interaction_library import BY_NAME, with_variant
from pipeline.plot.lexicon import (INTERACTION_VARIANTS, RISING_RECEIVER, SEATED_ACTOR, SEATED_INTERACTIONS,
                                    SEATED_RECEIVER)
from pipeline.plot.orders import Order, OrderSet
from pipeline.plot.parser import parse_plot
from pipeline.plot.validate import check_valid, validate_and_repair

HELP = "one person helps the other up."


def orders_of(plot, labels, cast=None):
    orders = validate_and_repair(parse_plot(plot, cast or {}, labels), labels)
    assert check_valid(orders, labels) == []
    return orders


def kinds(rows):
    return [(o.kind, o.action or o.target) for o in rows]


def test_rising_receivers_are_the_librarys_from_down():
    assert RISING_RECEIVER == {spec.name for spec in LIBRARY if spec.from_down}
    assert SEATED_INTERACTIONS == {spec.name for spec in LIBRARY if spec.seated_ok}
    assert SEATED_RECEIVER == {spec.name for spec in LIBRARY if spec.seated_receiver}
    assert SEATED_ACTOR == {spec.name for spec in LIBRARY if spec.seated_actor}


def test_a_sitting_receiver_is_kissed_where_she_sits(nlp, scenes):
    # Kissed, handed a cup, patted, waved or bowed to: she stays seated (before: a stand was inserted);
    # hugged or slapped, she is got up first; the actor always stands; the seat carries on after.
    labels = scenes["living_room"]
    for verb, action in (("kisses her", "kiss"), ("hands her a cup", "hand_over"),
                         ("pats her on the shoulder", "pat_shoulder"), ("waves at her", "wave")):
        orders = orders_of(f"Amy is sitting on the sofa. Jack walks over and {verb}.", labels)
        assert kinds(orders.characters["Amy"]) == [("start", "sofa"), ("interact", action)], verb
    for verb, action in (("hugs her", "hug"), ("slaps her", "slap")):
        orders = orders_of(f"Amy is sitting on the sofa. Jack walks over and {verb}.", labels)
        assert kinds(orders.characters["Amy"]) == [("start", "sofa"), ("stand", "sofa"), ("interact", action)], verb
    later = orders_of("Amy is sitting on the sofa. Jack kisses her. Then she walks to the window.", labels)
    assert kinds(later.characters["Amy"]) == [("start", "sofa"), ("interact", "kiss"), ("stand", "sofa"),
                                              ("walk", "window")]
    seated_actor = orders_of("Jack sits on the armchair. Amy sits on the sofa. Jack kisses her.", labels)
    assert ("stand", "armchair") in kinds(seated_actor.characters["Jack"])
    assert ("stand", "sofa") not in kinds(seated_actor.characters["Amy"])
    # a seated giver hands it over from her seat (the library's seated_actor): the receiver comes to her
    giver = orders_of("Mia is sitting on the sofa. She hands Ben a cup.", labels)
    assert kinds(giver.characters["Mia"]) == [("start", "sofa"), ("interact", "hand_over")]


def test_a_kiss_on_the_cheek_keeps_the_cheek(nlp, scenes):
    # The order text carries the variant's words, so the library plays the cheek kiss (before: "one person
    # kisses the other." and a kiss on the lips); a plain kiss stays plain.
    for action, variants in INTERACTION_VARIANTS.items():
        assert {name for name, _ in BY_NAME[action].variants} == {word for word, _ in variants}
    labels = scenes["living_room"]
    for plot, variant in (("Jack kisses Amy on the cheek.", "cheek"), ("Jack kisses Amy.", ""),
                          ("Amy is sitting on the sofa. Jack walks over and kisses her on the cheek.", "cheek")):
        kiss = next(o for o in orders_of(plot, labels).characters["Jack"] if o.kind == "interact")
        assert with_variant(BY_NAME["kiss"], kiss.text).variant == variant, (plot, kiss.text)


def test_validator_keeps_a_sitting_or_lying_receiver_of_a_kiss(scenes):
    # one asleep on the bed is kissed where she lies (the actor bends over her); she stood up before
    labels = scenes["bedroom"]
    kiss = "one person kisses the other."
    for pose, kinds_after in (("sit", ["start", "interact"]), ("lie", ["start", "interact"])):
        orders = OrderSet({"Lena": [Order("start", "bed", pose=pose), Order("interact", None, kiss, "Max", "receiver",
                                                                            "kiss")],
                           "Max": [Order("interact", None, kiss, "Lena", "actor", "kiss")]},
                          genders={"Lena": "female", "Max": "male"})
        repaired = validate_and_repair(orders, labels)
        assert [o.kind for o in repaired.characters["Lena"]] == kinds_after, pose
        assert check_valid(repaired, labels) == []


def test_seated_talk_is_an_interaction_without_stands(nlp, scenes):
    orders = orders_of("Lena sits on the bed. Max sits on the chair. They talk.", scenes["bedroom"])
    for name, seat in (("Lena", "bed"), ("Max", "chair")):
        assert kinds(orders.characters[name]) == [("walk", seat), ("sit", seat), ("interact", "talk")]
    # the seat carries on after the talk: a later walk stands up first
    jack = orders_of("Jack sits on the sofa. Amy comes in and they talk. Then Jack walks to the window.",
                     scenes["living_room"]).characters["Jack"]
    assert kinds(jack) == [("walk", "sofa"), ("sit", "sofa"), ("interact", "talk"), ("stand", "sofa"),
                           ("walk", "window")]


def test_helped_up_from_a_seat_gets_no_stand_first(nlp, scenes):
    orders = orders_of("Amy sits on the sofa. Tom sits on the armchair. Tom helps Amy up. Then she walks to the "
                       "window.", scenes["living_room"])
    amy, tom = orders.characters["Amy"], orders.characters["Tom"]
    assert kinds(amy) == [("walk", "sofa"), ("sit", "sofa"), ("interact", "help_up"), ("walk", "window")]
    # the helper still stands up first
    assert kinds(tom)[-2:] == [("stand", "armchair"), ("interact", "help_up")]


def test_validator_keeps_a_seated_receiver_and_stands_an_actor(scenes):
    labels = scenes["living_room"]
    orders = OrderSet({
        "Amy": [Order("start", "sofa", pose="sit"), Order("interact", None, HELP, "Tom", "receiver", "help_up"),
                Order("walk", "door")],
        "Tom": [Order("start", "armchair", pose="sit"), Order("interact", None, HELP, "Amy", "actor", "help_up")],
    }, genders={"Amy": "female", "Tom": "male"})
    repaired = validate_and_repair(orders, labels)
    assert [o.kind for o in repaired.characters["Amy"]] == ["start", "interact", "walk"]
    assert [o.kind for o in repaired.characters["Tom"]] == ["start", "stand", "interact"]
    assert check_valid(repaired, labels) == []
    # the same orders with a slap: the seated receiver must stand first, and check_valid says so
    slap = OrderSet({"Amy": [Order("start", "sofa", pose="sit"),
                             Order("interact", None, "one person slaps the other.", "Tom", "receiver", "slap")],
                     "Tom": [Order("interact", None, "one person slaps the other.", "Amy", "actor", "slap")]})
    assert any("while sitting" in problem for problem in check_valid(slap, labels))


def test_hyphenated_verbs_are_one_word(nlp, scenes):
    orders = orders_of("Mia fist-bumps Leo and then sits on the sofa.", scenes["living_room"])
    mia = orders.characters["Mia"]
    assert mia[0].kind == "act" and mia[0].action is None and "fist-bumps" in mia[0].text
    assert kinds(mia)[1:] == [("walk", "sofa"), ("sit", "sofa")]
    both = orders_of("Jack and Tom arm-wrestle at the coffee table.", scenes["living_room"])
    for name in ("Jack", "Tom"):
        assert [o.text for o in both.characters[name] if o.kind == "act"] == ["arm-wrestle"]


def test_does_a_thing_is_an_unknown_action_there(nlp, scenes):
    amy = orders_of("Amy does push-ups by the window.", scenes["living_room"]).characters["Amy"]
    # her first action there: she is there (the start keeps the words that put her there)
    assert amy[0] == Order("start", "window", "Amy does push-ups by the window", pose="stand", sentence=0)
    assert amy[1].kind == "act" and amy[1].action is None and "push-ups" in amy[1].text
    assert any(r.rule == "unknown-action" for r in orders_of("Amy does push-ups.", scenes["living_room"]).repairs)


def test_gender_from_names_list_pronouns_else_a_warning_with_the_fix(nlp, scenes):
    labels = scenes["living_room"]
    assert parse_plot("Ingrid walks to the window.", {}, labels).genders == {"Ingrid": "female"}
    assert parse_plot("Kwame nods.", {}, labels).genders == {"Kwame": "male"}
    # a name no list has: the plot's pronoun says it
    assert parse_plot("Xochitl walks in. Tom waves at her.", {}, labels).genders["Xochitl"] == "female"
    unknown = parse_plot("Zorblax nods.", {}, labels)
    (warning,) = [r.message for r in unknown.repairs if r.rule == "gender-default"]
    assert "Zorblax" in warning and '--cast "Zorblax:female"' in warning
    # the cast always wins
    assert parse_plot("Ingrid walks to the window.", {"Ingrid": "male"}, labels).genders == {"Ingrid": "male"}


def test_an_act_names_whom_it_is_done_to(nlp, scenes):
    labels = scenes["living_room"]
    jack = orders_of("Jack kneels down and proposes to Amy.", labels).characters["Jack"]
    assert (jack[0].action, jack[0].partner) == ("kneel", "Amy")
    paul = orders_of("Paul nods at Nina. She smiles and waves at him.", labels).characters["Paul"]
    assert (paul[0].action, paul[0].partner) == ("nod", "Nina")
    alone = orders_of("Tom kneels by the window.", labels).characters["Tom"]
    assert alone[-1].action == "kneel" and alone[-1].partner is None


def test_act_partner_in_brackets_and_validation(scenes):
    from pipeline.errors import OrderError
    from pipeline.plot.brackets import format_orders, parse_orders

    labels = scenes["living_room"]
    orders = parse_orders("Jack: [ACT kneel with Amy | ACT look with Amy at tv]\nAmy: [STAY]", labels)
    assert orders.characters["Jack"] == [Order("act", None, None, "Amy", action="kneel"),
                                         Order("act", "tv", None, "Amy", action="look")]
    assert format_orders(orders).splitlines()[0] == "Jack: [ACT kneel with Amy | ACT look with Amy at tv]"
    assert check_valid(validate_and_repair(orders, labels), labels) == []
    try:
        validate_and_repair(parse_orders("Jack: [ACT nod with Zed]\nAmy: [STAY]", labels), labels)
    except OrderError as error:
        assert "Zed" in str(error) and "not another character" in str(error)
    else:
        raise AssertionError("an act partner who is no character must be an error")
    wrong = OrderSet({"Jack": [Order("stay", partner="Amy")], "Amy": [Order("stay")]})
    assert any("partner" in problem for problem in check_valid(wrong, labels))


def _summary(rows):
    return [(o.kind, o.action, o.target, o.partner) for o in rows]


def test_rules_from_v1s_misses(nlp, scenes):
    """v1 became a development set this session: each of its misses' causes, in a sentence of my own."""
    living, cafe, bedroom = scenes["living_room"], scenes["cafe"], scenes["bedroom"]
    # an interaction done from a place: the actor is there (session 8: there from the start, as a first move)
    zoe = orders_of("Mia waves at Tom from the window.", living).characters["Mia"]
    assert _summary(zoe)[:2] == [("start", None, "window", None), ("interact", "wave", None, "Tom")]
    # storming off through the door leaves, with the storm clip first; tiptoeing in plays the tiptoe clip, to
    # where the next clause sends them (session 6: was a tiptoe to nowhere, then a walk there)
    paul = orders_of("Leo stormed off through the door.", living).characters["Leo"]
    assert [(o.kind, o.action) for o in paul] == [("act", "storm_off"), ("leave", None)]
    cormac = orders_of("Ravi tiptoes in and stands by the window.", bedroom).characters["Ravi"]
    assert [(o.kind, o.action, o.target) for o in cormac] == [("start", "enter", "door"), ("act", "tiptoe", "window")]
    # drinks named by what is drunk; an arm around someone is a side hug, said once
    assert ("act", "drink", "counter", None) in _summary(
        orders_of("Tom finishes his coffee at the counter.", cafe).characters["Tom"])
    hug = orders_of("Sam puts his arm around Lucy and gives her a side hug.", living, {"Sam": "male"})
    assert [o.action for o in hug.characters["Sam"]] == ["side_hug"]
    # looking outside from the window; paying before leaving happens first, at the counter
    assert [o.action for o in orders_of("Zoe walks to the window and looks outside.", living).characters["Zoe"]
            if o.kind == "act"] == ["look_window"]
    sara = orders_of("Nina leaves after paying at the counter.", cafe).characters["Nina"]
    assert [o.kind for o in sara] == ["walk", "act", "leave"] and sara[0].target == "counter"
    # telling someone a story is a conversation; a laugh or a sigh is an action the library lacks, reported
    talk = orders_of("Tom tells Amy a story and she laughs.", living)
    assert [o.action for o in talk.characters["Tom"]] == ["talk"]
    amy = talk.characters["Amy"]
    assert amy[-1].kind == "act" and amy[-1].action is None and "laughs" in amy[-1].text
    assert any(r.rule == "unknown-action" and "sighs" in r.message
               for r in orders_of("Dmitri sits on the bed and sighs.", bedroom).repairs)


@pytest.mark.parametrize("plot, action", [
    ("Lena is asleep on the bed. Tom tiptoes in, kisses her on the forehead and leaves.", "kiss"),
    ("Lena lies on the bed. Tom walks over and hands her a cup of tea.", "hand_over"),
    ("Lena is lying on the bed. Tom pats her on the shoulder.", "pat_shoulder"),
])
def test_one_lying_on_the_bed_stays_lying_when_kissed_or_handed_something(nlp, scenes, plot, action):
    orders = orders_of(plot, scenes["bedroom"], {"Lena": "female", "Tom": "male"})
    lena = orders.characters["Lena"]
    assert "stand" not in [o.kind for o in lena]  # was: she stood up for it
    assert any(o.kind == "interact" and o.action == action and o.role == "receiver" for o in lena)
    assert check_valid(orders, scenes["bedroom"]) == []
    # one lying who is slapped or hugged still gets up first
    hug = orders_of("Lena is lying on the bed. Tom hugs her.", scenes["bedroom"], {"Lena": "female", "Tom": "male"})
    assert "stand" in [o.kind for o in hug.characters["Lena"]]
