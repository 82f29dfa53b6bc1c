"""Parser rules of session 11 (issue 13) on timing and who does what to whom, found by the probes of
tests/plot/dev_timing_s11 and tests/plot/dev_stranger_s11. Each was wrong before (the comment on each case says
how); a guard says it passes before too."""

import pytest

from test_rules_s4 import orders_of
from test_rules_s10 import interactions_of

CAST = {"Kurt": "male", "Jannik": "male", "Ella": "female", "Nora": "female", "Timo": "male", "Lukas": "male"}


@pytest.mark.parametrize("plot, actor, receiver, action", [
    ("Kurt walks over to Jannik. He punches him in the stomach.", "Kurt", "Jannik", "punch"),
    ("Ella walks up to Nora at the counter. She slaps her.", "Ella", "Nora", "slap"),
    ("Kurt sits down next to Jannik on the sofa, and he kisses him on the cheek.", "Kurt", "Jannik", "kiss"),
])
def test_a_subject_pronoun_goes_on_with_the_subject_before(nlp, scenes, plot, actor, receiver, action):
    scene = "cafe" if "counter" in plot else "living_room"
    orders = orders_of(plot, scenes[scene], CAST)
    assert (action, receiver, "actor") in interactions_of(orders, actor)  # was: the one named last acted


@pytest.mark.parametrize("plot, actor, receiver, action", [
    ("Ella shoves Nora. She shoves her back.", "Nora", "Ella", "push"),  # guard: passes before too
    ("Kurt slaps Jannik. Jannik stares at him. Then he slaps him back.", "Jannik", "Kurt", "slap"),  # guard
    ("Ella kicks Nora. Nora stumbles, then she kicks her too.", "Nora", "Ella", "kick"),  # guard
])
def test_a_reply_is_the_turn_of_the_one_it_was_done_to(nlp, scenes, plot, actor, receiver, action):
    orders = orders_of(plot, scenes["living_room"], CAST)
    assert (action, receiver, "actor") in interactions_of(orders, actor)


def test_one_handed_something_goes_on_with_it(nlp, scenes):
    orders = orders_of("Lukas hands Timo a cup of tea. He takes a sip.", scenes["cafe"], CAST)  # guard
    assert [o.action for o in orders.characters["Timo"] if o.kind == "act"] == ["drink"]


HANDS = {"Tove": "female", "Arne": "male", "Ilka": "female", "Bernd": "male", "Odin": "male", "Eira": "female"}


@pytest.mark.parametrize("plot, giver, receiver", [
    ("Tove finds the tickets and gives them to Arne.", "Tove", "Arne"),  # was: an unknown act ('to' a dative)
    ("Arne sits at a table with Tove. She wants the salt, so he passes it across.", "Arne", "Tove"),  # was: unknown
    ("Arne hands the letter over to Tove.", "Arne", "Tove"),  # guard: passes before too
    ("Tove is waiting at the counter. Arne serves her.", "Arne", "Tove"),  # was: an unknown act
    ("Tove sits at a table. Arne fetches her a cup of tea.", "Arne", "Tove"),  # was: an unknown act
    ("Tove sits at a table. Arne gets her a glass of water.", "Arne", "Tove"),  # was: an unknown act
    ("Arne offers Ilka a biscuit from the tin.", "Arne", "Ilka"),  # guard (the biscuit read as Ilka's apposition)
])
def test_a_hand_over_in_more_wordings(nlp, scenes, plot, giver, receiver):
    orders = orders_of(plot, scenes["cafe"], HANDS)
    assert ("hand_over", receiver, "actor") in interactions_of(orders, giver)


@pytest.mark.parametrize("plot", [
    "Ilka sits on the sofa. Bernd collects the cups and brings them to the counter.",  # was: a hand-over to Ilka
    "Bernd picks up the tray and carries it to the counter.",  # was: an unknown act 'carries' after the walk
])
def test_what_is_carried_to_a_place_is_given_to_nobody(nlp, scenes, plot):
    orders = orders_of(plot, scenes["cafe"], HANDS)
    rows = orders.characters["Bernd"]
    assert not interactions_of(orders, "Bernd")
    assert [(o.kind, o.target) for o in rows][-1] == ("walk", "counter")  # was: an unknown act 'brings' after it


def test_one_on_one_knee_is_given_nothing(nlp, scenes):
    orders = orders_of("Ilka gets down on one knee in front of Bernd.", scenes["cafe"], HANDS)  # guard
    assert not interactions_of(orders, "Ilka")


@pytest.mark.parametrize("plot", ["Odin does a handstand and Eira applauds.", "Odin juggles and Eira claps."])
def test_applause_after_an_unknown_act_waits_for_it(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"], HANDS)
    unknown = [i for i, o in enumerate(orders.characters["Odin"]) if o.kind == "act" and o.action is None]
    clap = next(o for o in orders.characters["Eira"] if o.action == "clap")
    assert unknown and ("Odin", unknown[-1]) in clap.after  # was: Eira made the unknown act's partner, no wait


SERIES = {"Mia": "female", "Tom": "male", "Nora": "female", "Kurt": "male", "Jannik": "male"}


@pytest.mark.parametrize("plot, actor, receiver, action", [
    ("Mia enters, hugs Tom, and sits down.", "Mia", "Tom", "hug"),  # was: Tom hugged her
    ("Mia laughs, hugs Tom, and leaves.", "Mia", "Tom", "hug"),  # was: Tom hugged her
    ("Tom is on the sofa. Mia enters, hugs Tom, and sits down next to him.", "Mia", "Tom", "hug"),  # was: Tom hugged
    ("Mia enters, hugs Tom, sits down.", "Mia", "Tom", "hug"),  # was: Tom hugged her
    ("Kurt enters, slaps Jannik, and leaves.", "Kurt", "Jannik", "slap"),  # guard: passes before too
    ("Nora walked over, hugged Tom, and sat down beside him.", "Nora", "Tom", "hug"),  # guard
])
def test_a_comma_series_of_verbs_is_the_subjects(nlp, scenes, plot, actor, receiver, action):
    orders = orders_of(plot, scenes["living_room"], SERIES)
    assert (action, receiver, "actor") in interactions_of(orders, actor)


def test_a_comma_series_keeps_its_order_and_walks_once(nlp, scenes):
    orders = orders_of("Mia enters, hugs Tom, and sits down.", scenes["living_room"], SERIES)
    kinds = [o.kind for o in orders.characters["Mia"]]
    assert kinds == ["start", "interact", "walk", "sit"]  # was: a walk to nowhere before the hug
    assert {o.sentence or 0 for o in orders.characters["Mia"]} == {0}  # one sentence as written


@pytest.mark.parametrize("plot, actor, kinds", [
    ("Nora walked over, hugged Tom, and sat down beside him.", "Nora", ["walk", "interact", "walk", "sit"]),  # guard
    ("Tom sits on the sofa. Kurt walks over, sits on the armchair, then leaves.", "Kurt", ["walk", "sit", "stand",
                                                                                            "leave"]),  # guard
    ("Mia paces by the window, then sits down in the armchair.", "Mia", ["walk", "act", "walk", "sit"]),  # guard
    ("Mia checks the plant, looks out of the window and then walks out.", "Mia",
     ["walk", "act", "walk", "act", "leave"]),  # guard
])
def test_a_comma_series_leaves_walks_where_they_were(nlp, scenes, plot, actor, kinds):
    orders = orders_of(plot, scenes["living_room"], SERIES)
    assert [o.kind for o in orders.characters[actor]] == kinds


@pytest.mark.parametrize("text", [
    "Mia buys cups, plates, and drinks.",  # a list of things
    "Tom, who enters, hugs Mia.",  # a relative clause
    "Tom, Mia and Nora entered, hugged, and sat down.",  # a list of names leads it
    "Mia enters, Tom waves, and she sits down.",  # each clause its own subject
])
def test_what_is_no_comma_series_stays_as_written(text):
    from pipeline.plot.clauses import split_series
    from pipeline.plot.parser import _english_verbs

    assert split_series(text, set(SERIES), _english_verbs(), []) == (text, [], [])


def test_a_comma_series_moves_the_joints_after_it():
    from pipeline.plot.clauses import split_joints, split_series
    from pipeline.plot.parser import _english_verbs

    text, added = split_joints("Kurt hugs Mia and Tom kisses Nora, waves, and leaves.", set(SERIES), _english_verbs())
    text, moved, series = split_series(text, set(SERIES), _english_verbs(), added)
    assert text == "Kurt hugs Mia. Tom kisses Nora. Tom waves. Tom leaves."
    assert [text[i:i + 9] for i in moved] == ["Tom kisse"]
    assert [text[i:i + 9] for i in series] == ["Tom waves", "Tom leave"]


def test_a_relative_clause_keeps_the_series_as_written(nlp, scenes):
    orders = orders_of("Mia packs her bag, hugs Nora, who is sitting in the armchair, and walks out.",
                       scenes["living_room"], SERIES)  # guard: split, Nora walked out
    assert "leave" in [o.kind for o in orders.characters["Mia"]]
    assert "leave" not in [o.kind for o in orders.characters["Nora"]]


REPLIES = {"Seo-yeon": "female", "Min-jun": "male", "Elsa": "female", "Karin": "female", "Mia": "female",
           "Marek": "male", "Lotte": "female", "Rina": "female", "Dov": "male"}


def test_a_hyphenated_name_starts_a_clause_of_its_own(nlp, scenes):
    orders = orders_of("Min-jun spills his coffee and Seo-yeon hands him a napkin.", scenes["cafe"], REPLIES)
    assert ("hand_over", "Min-jun", "actor") in interactions_of(orders, "Seo-yeon")  # was: Min-jun handed it


@pytest.mark.parametrize("plot, action", [
    ("Elsa bows to Karin, and Karin bows too.", "bow"),  # was: Karin bowed to no one, no wait
    ("Elsa waves at Karin. Karin waves as well.", "wave"),  # was: the same
    ("Elsa hugs Karin. Karin bows in return.", "bow"),  # was: the same
])
def test_too_from_the_one_it_was_done_to_is_done_back(nlp, scenes, plot, action):
    orders = orders_of(plot, scenes["living_room"], REPLIES)
    done = next(o for o in orders.characters["Karin"] if o.action == action and o.role != "receiver")
    assert (done.partner, done.role) == ("Elsa", "actor") and done.after


def test_too_from_a_third_is_done_to_no_one(nlp, scenes):
    orders = orders_of("Elsa waves at Karin. Mia waves too.", scenes["living_room"], REPLIES)  # guard
    assert not interactions_of(orders, "Mia")


@pytest.mark.parametrize("plot, who, waits_for", [
    ("Rina pays at the counter. By the time Dov sits down at a table, she has already left.", "Dov", "Rina"),
    ("Marek sits down on the sofa. As soon as he is seated, Lotte walks over to the window.", "Lotte", "Marek"),
])
def test_a_time_clause_with_no_order_of_its_own_still_times(nlp, scenes, plot, who, waits_for):
    orders = orders_of(plot, scenes["cafe"], REPLIES)  # was: no wait ('by the time'; a passive's subject)
    assert any(name == waits_for for o in orders.characters[who] for name, _ in o.after)


@pytest.mark.parametrize("plot, who, waits_for", [
    ("Britta sits on the sofa, where she is tickled by Anselm.", "Anselm", "Britta"),  # was: no wait
    ("Tom goes to the counter, where Amy hands him a cup.", "Amy", "Tom"),  # was: no wait
])
def test_a_where_clause_comes_once_one_is_there(nlp, scenes, plot, who, waits_for):
    orders = orders_of(plot, scenes["cafe"], {"Britta": "female", "Anselm": "male", "Amy": "female", "Tom": "male"})
    assert any(name == waits_for for o in orders.characters[who] for name, _ in o.after)


def test_looking_out_of_it_is_out_of_the_window_named(nlp, scenes):
    orders = orders_of("Hugo is sitting on the sofa. Vera points at the window. He looks out of it.",
                       scenes["living_room"], {"Hugo": "male", "Vera": "female"})
    rows = orders.characters["Hugo"]
    assert [o.action for o in rows if o.kind == "act"] == ["look_window"]  # was: a look at nothing, no wait
    assert any(name == "Vera" for o in rows for name, _ in o.after)


@pytest.mark.parametrize("plot, walker, partner", [
    ("Kurt walks over. He hugs Mia.", "Kurt", "Mia"),  # was: an unknown act 'walks over', no walk
    ("Mia is on the sofa. Kurt walks over. He kisses her.", "Kurt", "Mia"),  # was: the same
])
def test_a_walk_over_goes_to_the_one_the_next_sentence_does_it_to(nlp, scenes, plot, walker, partner):
    orders = orders_of(plot, scenes["living_room"], SERIES)
    first = orders.characters[walker][0]
    assert (first.kind, first.partner) == ("walk", partner)
