"""Parser rules of session 10 (issue 13), found by the fresh probes of tests/plot/dev_probes_s10. Each was
wrong before (the comment on each case says how)."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Matteo": "male", "Yusra": "female", "Cormac": "male", "Saoirse": "female", "Fiona": "female",
        "Gorm": "male", "Nora": "female", "Emil": "male"}


@pytest.mark.parametrize("plot, waiter, awaited", [
    ("Matteo pays at the counter and leaves. When he has gone, Yusra sits down at a table.", "Yusra", "Matteo"),
    ("Saoirse was at the wardrobe. Cormac sat on the bed; after he had sat down, she crossed over to the window.",
     "Saoirse", "Cormac"),
    ("Cormac walks to the window. Once he has got there, Saoirse sits on the sofa.", "Saoirse", "Cormac"),
])
def test_a_time_clause_restating_an_earlier_order_waits_for_it(nlp, scenes, plot, waiter, awaited):
    scene = "cafe" if "counter" in plot else "bedroom" if "bed" in plot else "living_room"
    orders = orders_of(plot, scenes[scene], CAST)
    last = len(orders.characters[awaited]) - 1
    first = next(o for o in orders.characters[waiter] if o.kind != "start")
    assert (awaited, last) in first.after  # was: no after (the clause added no order to wait for)


def interactions_of(orders, name):
    return [(o.action, o.partner, o.role) for o in orders.characters[name] if o.kind == "interact"]


def test_an_infinitive_of_purpose_is_done_by_its_verbs_subject(nlp, scenes):
    plot = "Fiona lets herself in, walks over to Gorm at the counter and hugs him, then goes to sit on the sofa."
    orders = orders_of(plot, scenes["cafe"], CAST)
    assert [o.kind for o in orders.characters["Gorm"]] == ["start", "interact"]  # was: Gorm walked and sat
    assert [(o.kind, o.target) for o in orders.characters["Fiona"]][-2:] == [("walk", "sofa"), ("sit", "sofa")]


def test_one_waited_for_before_an_infinitive_still_does_it(nlp, scenes):
    orders = orders_of("Gorm waits for Fiona to sit down on the sofa before he sits in the armchair.",
                       scenes["living_room"], CAST)
    assert [o.kind for o in orders.characters["Fiona"]] == ["walk", "sit"]  # a guard: passes before too


@pytest.mark.parametrize("plot", ["Fiona comes in and says hello to him.", "Fiona says hi to Gorm and sits down."])
def test_a_greeting_said_to_someone_is_a_wave_to_them(nlp, scenes, plot):
    orders = orders_of("Gorm is on the sofa. " + plot, scenes["living_room"], CAST)
    assert ("wave", "Gorm", "actor") in interactions_of(orders, "Fiona")  # was: dropped


@pytest.mark.parametrize("plot", ["Gorm holds out his hand. Fiona shakes it.",
                                  "Gorm offers his hand and Fiona shakes it.",
                                  "Gorm extends a hand; Fiona shakes it."])
def test_a_hand_held_out_and_shaken_is_a_handshake(nlp, scenes, plot):
    orders = orders_of(plot, scenes["cafe"], CAST)
    assert interactions_of(orders, "Fiona") == [("handshake", "Gorm", "mutual")]  # was: two unknown acts
    assert [o.kind for o in orders.characters["Gorm"]] == ["interact"]


def test_one_who_got_up_only_to_greet_sits_back_for_a_talk(nlp, scenes):
    plot = "Gorm sits at a table. Fiona comes over, and they shake hands. She sits down opposite him and they talk."
    rows = [(o.kind, o.target, o.action) for o in orders_of(plot, scenes["cafe"], CAST).characters["Gorm"]]
    handshake = rows.index(("interact", None, "handshake"))
    # was: he stood for the handshake and talked standing over her
    assert rows[handshake + 1:] == [("walk", "chair", None), ("sit", "chair", None), ("interact", None, "talk")]


def acts_of(orders, name):
    return [o.action for o in orders.characters[name] if o.kind == "act"]


@pytest.mark.parametrize("plot, name", [
    ("Gorm is slumped in the armchair. Fiona stands over him, arms folded.", "Fiona"),  # was: nothing for Fiona
    ("Gorm leans against the bookshelf, his arms crossed.", "Gorm"),  # was: no cross_arms
    ("Fiona waits by the window with her arms crossed.", "Fiona"),  # a guard: passed before too
])
def test_an_absolute_phrase_of_crossed_arms_crosses_the_owners_arms(nlp, scenes, plot, name):
    assert "cross_arms" in acts_of(orders_of(plot, scenes["living_room"], CAST), name)


def test_a_verb_joined_to_crossed_arms_is_not_the_arms_owners(nlp, scenes):
    plot = ("Gorm stands by the window the whole time, his arms crossed, while his sister Fiona packs her bag, "
            "hugs Yusra, who is sitting in the armchair, and walks out.")
    orders = orders_of(plot, scenes["living_room"], CAST)
    assert [o.kind for o in orders.characters["Fiona"]][-2:] == ["interact", "leave"]
    assert "cross_arms" in acts_of(orders, "Gorm") and "interact" not in [o.kind for o in orders.characters["Gorm"]]


def places_of(orders, name):
    return [(o.kind, o.target) for o in orders.characters[name] if o.kind != "start"]


def test_an_adverb_of_several_words_leaves_the_verb_a_verb(nlp, scenes):
    plot = "Fiona walks over to the window, then to the desk, and at last lies down on the bed."
    assert places_of(orders_of(plot, scenes["bedroom"], CAST), "Fiona")[-1] == ("lie", "bed")  # was: no lie


@pytest.mark.parametrize("plot, route", [
    ("First Fiona visits the nightstand, then the wardrobe, then the bed.", ["nightstand", "wardrobe", "bed"]),
    ("Fiona visits the wardrobe and the desk.", ["wardrobe", "desk"]),  # was: an unknown act at the wardrobe
])
def test_a_visit_walks_to_each_place_in_turn(nlp, scenes, plot, route):
    assert places_of(orders_of(plot, scenes["bedroom"], CAST), "Fiona") == [("walk", place) for place in route]


@pytest.mark.parametrize("plot, other", [
    ("Fiona is lying in bed. Gorm comes in and sits on the edge of the bed. Fiona sits up.", 2),
    ("Fiona is lying on the bed. Gorm walks in and sits on the chair. Fiona sits up.", 2),
])
def test_one_lying_who_sits_up_next_waits_for_what_was_just_done(nlp, scenes, plot, other):
    rows = orders_of(plot, scenes["bedroom"], CAST).characters["Fiona"]
    sit = next(o for o in rows if o.kind == "sit")
    assert sit.after == (("Gorm", other),)  # was: no after (her sit up started with his walk in)


@pytest.mark.parametrize("plot, action", [("Fiona hands Gorm his coat.", "hand_over"),  # was: an unknown act
                                          ("Nora waves Emil over.", "wave")])  # was: a wave to nobody
def test_a_name_right_after_the_verb_is_its_object_however_the_parse_hangs_it(nlp, scenes, plot, action):
    actor, receiver = plot.split()[0], plot.split()[2]
    assert (action, receiver, "actor") in interactions_of(orders_of(plot, scenes["living_room"], CAST), actor)


@pytest.mark.parametrize("plot", ["Gorm is about to leave when Fiona calls him back. He returns to the counter.",
                                  "Gorm tries to leave. Fiona stops him and he returns to the counter."])
def test_a_leave_only_meant_or_tried_is_a_walk_to_the_door(nlp, scenes, plot):
    rows = places_of(orders_of(plot, scenes["cafe"], CAST), "Gorm")
    assert rows == [("walk", "door"), ("walk", "counter")]  # was: a leave, and 'returns' lost


def test_a_sit_prevented_before_it_can_happen_is_not_played(nlp, scenes):
    orders = orders_of("Before Gorm can sit down, Fiona pushes him away from the sofa.", scenes["living_room"], CAST)
    assert [o.kind for o in orders.characters["Gorm"]] == ["interact"]  # was: he sat after the push
    assert [o.kind for o in orders.characters["Fiona"]] == ["interact"]  # was: she started seated on the sofa


@pytest.mark.parametrize("labels, aim", [
    ({"sofa": ["Sofa_Corner"], "tv_cabinet": ["TV_Cabinet"], "door": ["Door"]}, "tv_cabinet"),  # was: the sofa
    ({"sofa": ["Sofa_Corner"], "door": ["Door"]}, None),  # was: the sofa
])
def test_watching_tv_on_a_seat_looks_at_the_tv_like_label_never_the_seat(nlp, labels, aim):
    from pipeline.plot.labels import SceneLabels

    orders = orders_of("Gorm watches TV on the corner sofa.", SceneLabels(labels), CAST)
    look = next(o for o in orders.characters["Gorm"] if o.kind == "act")
    assert (look.action, look.target) == ("look", aim)
    assert orders.characters["Gorm"][0].target == "sofa"


def test_a_before_clause_written_first_follows_every_action_joined_to_its_main_clause(nlp, scenes):
    plot = "Before sitting down at the desk, Fiona checks the wardrobe and looks out of the window."
    rows = places_of(orders_of(plot, scenes["bedroom"], CAST), "Fiona")
    assert rows[-2:] == [("walk", "chair"), ("sit", "chair")]  # was: she sat between the wardrobe and the window


def test_an_interaction_tried_but_stopped_is_not_played(nlp, scenes):
    orders = orders_of("Fiona sits on the sofa. Gorm tries to kiss her, but she pushes him away.",
                       scenes["living_room"], CAST)
    assert interactions_of(orders, "Gorm") == [("push", "Fiona", "receiver")]  # was: the kiss, then the push
    assert orders.characters["Gorm"][0].kind == "walk"  # he goes over to her


@pytest.mark.parametrize("plot", ["Fiona runs to the door and out into the street.",
                                  "Fiona sprints across the room to the door and out."])
def test_a_way_to_the_door_and_out_is_an_exit(nlp, scenes, plot):
    rows = orders_of(plot, scenes["living_room"], CAST).characters["Fiona"]
    assert [(o.kind, o.target) for o in rows] == [("leave", "door")] and rows[0].pace > 1  # was: a walk there
