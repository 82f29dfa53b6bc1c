"""Vocabulary of session 11 (issue 13, helper lexicon): phrasal and noun forms of acts and interactions
("sneaks a glance", "lets out a cheer", "knocks back", "taps away at", "claps him on the back", "lends him her
pen"), and words that must not be read as the act they look like ("puts the kettle on" is no put-down, "blows
her a kiss" no kiss). Each positive case was wrong on main ab8c474 (the comment says how); the sentences are
not those of tests/plot/dev_vocab_s11, whose families they test."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Ilse": "female", "Konrad": "male", "Maelle": "female", "Bastien": "male", "Signe": "female",
        "Torben": "male", "Ulrike": "female", "Wiktor": "male"}


def _scene(plot: str) -> str:
    if "counter" in plot or "a table" in plot:
        return "cafe"
    return "bedroom" if any(word in plot for word in ("bed", "desk", "wardrobe")) else "living_room"


def _acts(orders, who: str) -> list:
    return [o.action for o in orders.characters[who] if o.kind == "act"]


@pytest.mark.parametrize("plot, who, action", [
    ("Ilse steals a glance at the window.", "Ilse", "look"),  # was: unknown 'steals a glance ...'
    ("Konrad sneaks a peek at the bookshelf.", "Konrad", "look"),  # was: tiptoe to the bookshelf
    ("Maelle shoots Konrad a worried look.", "Maelle", "look"),  # was: unknown
    ("Bastien lets out a whoop.", "Bastien", "cheer"),  # was: unknown 'lets out a whoop'
    ("Signe punches the air.", "Signe", "cheer"),  # was: unknown
    ("Torben pumps his fist.", "Torben", "cheer"),  # was: unknown
    ("Ulrike throws her arms up in triumph.", "Ulrike", "cheer"),  # was: unknown
    ("Wiktor throws up his hands in despair.", "Wiktor", "shrug"),  # was: unknown
    ("Ilse falls to her knees.", "Ilse", "kneel"),  # was: unknown
    ("Konrad sinks to his knees by the sofa.", "Konrad", "kneel"),  # was: unknown
    ("Maelle sits on the sofa and necks her beer.", "Maelle", "drink"),  # was: unknown
    ("Bastien knocks back a whisky at the counter.", "Bastien", "drink"),  # was: unknown
    ("Signe flicks through the newspaper.", "Signe", "read"),  # was: unknown
    ("Torben sits at the desk and hammers away at the keyboard.", "Torben", "type"),  # was: unknown
    ("Ulrike sits at the desk and taps out a report.", "Ulrike", "type"),  # was: pat_shoulder alone, dropped
    ("Wiktor gives a shake of his head.", "Wiktor", "shake_head"),  # was: unknown
    ("Ilse gives a long yawn and a stretch.", "Ilse", "stretch"),  # was: unknown
    ("Konrad jabs a finger at the door.", "Konrad", "point"),  # was: unknown
    ("Maelle sits on the bed and checks her texts.", "Maelle", "phone"),  # was: unknown
    ("Bastien takes out a magazine and reads.", "Bastien", "pick_up"),  # was: unknown 'takes out a magazine'
    ("Signe ducks behind the sofa.", "Signe", "crouch"),  # was: unknown
])
def test_phrasal_and_noun_forms_of_acts(nlp, scenes, plot, who, action):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert action in _acts(orders, who)


@pytest.mark.parametrize("plot, who, action, partner", [
    ("Wiktor thumps Torben on the back.", "Wiktor", "pat_shoulder", "Torben"),  # was: punch
    ("Maelle claps Bastien on the shoulder.", "Maelle", "pat_shoulder", "Bastien"),  # was: a clap at him
    ("Bastien sits on the sofa. Signe lends him her phone.", "Signe", "hand_over", "Bastien"),  # was: unknown
    ("Torben sits at a table. Ulrike pours him a coffee.", "Ulrike", "hand_over", "Torben"),  # was: unknown
    ("Wiktor fetches Ilse a blanket.", "Wiktor", "hand_over", "Ilse"),  # was: unknown
    ("Konrad falls over and Maelle gives him a hand up.", "Maelle", "help_up", "Konrad"),  # was: unknown
    ("Bastien and Signe have a word by the door.", "Bastien", "talk", "Signe"),  # was: nothing
    ("Torben and Ulrike have a row by the bookshelf.", "Torben", "talk", "Ulrike"),  # was: nothing
    ("Wiktor lands an uppercut on Konrad.", "Wiktor", "punch", "Konrad"),  # was: unknown
    ("Ilse snaps a photo with Maelle by the window.", "Ilse", "photo", "Maelle"),  # was: unknown
])
def test_phrasal_and_noun_forms_of_interactions(nlp, scenes, plot, who, action, partner):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert (action, partner) in [(o.action, o.partner) for o in orders.characters[who] if o.kind == "interact"]


@pytest.mark.parametrize("plot, who", [
    ("Signe walks to the window and puts the radio on.", "Signe"),  # was: put_down
    ("Torben puts on his jacket and leaves.", "Torben"),  # was: put_down
    ("Ulrike drops to the floor and does push-ups.", "Ulrike"),  # was: put_down
    ("Wiktor is sitting on the sofa. Ilse blows him a kiss.", "Ilse"),  # was: a kiss (a walk over and a contact)
])
def test_look_alike_words_are_unknown_actions_not_the_act_they_look_like(nlp, scenes, plot, who):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert not {"put_down", "kiss"} & {o.action for o in orders.characters[who]}
    unknown = [o.text for o in orders.characters[who] if o.kind == "act" and o.action is None]
    assert unknown and any(r.rule == "unknown-action" and r.character == who for r in orders.repairs)


@pytest.mark.parametrize("plot, who, action", [
    ("Konrad puts the cup down on the coffee table.", "Konrad", "put_down"),
    ("Maelle sets her glass on the counter.", "Maelle", "put_down"),
    ("Bastien takes a book off the bookshelf.", "Bastien", "pick_up"),
    ("Signe taps Torben on the shoulder.", "Signe", None),  # a pat (below), no typing
])
def test_the_families_keep_what_they_read_before(nlp, scenes, plot, who, action):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    if action is None:
        assert [(o.action, o.partner) for o in orders.characters[who] if o.kind == "interact"] == [
            ("pat_shoulder", "Torben")]
    else:
        assert action in _acts(orders, who)


def test_angry_walks_are_storms(nlp, scenes):
    """'stomps off', 'stalks off' play the storm_off clip as 'storms off' does (were fast exits)."""
    for verb in ("stomps", "stalks", "storms"):
        orders = orders_of(f"Ilse and Konrad argue by the window. Konrad {verb} off.", scenes["living_room"], CAST)
        assert "storm_off" in _acts(orders, "Konrad"), verb


@pytest.mark.parametrize("verb", ["gets", "leaps", "struggles"])
def test_getting_to_ones_feet_is_standing_up(nlp, scenes, verb):
    """'gets to his feet' after sitting: a stand (was nothing, or a walk to nowhere)."""
    orders = orders_of(f"Konrad is sitting in the armchair. He {verb} to his feet.", scenes["living_room"], CAST)
    assert [o.kind for o in orders.characters["Konrad"]][:2] == ["start", "stand"]


def test_a_thing_is_picked_up_where_it_is_not_where_it_goes(nlp, scenes):
    """'pulls out a book and sinks into the armchair with it': the parse hangs 'into the armchair' on 'pulls';
    the pick-up is at the bookshelf, then the walk to the armchair (was: unknown 'pulls out a book into ...')."""
    orders = orders_of("Signe is standing at the bookshelf. She pulls out a book and sinks into the armchair with it.",
                       scenes["living_room"], CAST)
    rows = [(o.kind, o.action, o.target) for o in orders.characters["Signe"]]
    pick = next(i for i, row in enumerate(rows) if row[1] == "pick_up")
    assert rows[pick][2] != "armchair" and ("walk", None, "armchair") in rows[pick + 1:], rows


def _interactions(orders, who: str) -> list:
    return [(o.action, o.partner) for o in orders.characters[who] if o.kind == "interact"]


@pytest.mark.parametrize("plot, who, action, partner", [
    ("Konrad is sitting in the armchair. Ilse comes in and greets him with a nod.", "Ilse", "nod", "Konrad"),
    ("Konrad greets Ilse with a little bow.", "Konrad", "bow", "Ilse"),  # the bow interaction
    ("Signe welcomes Torben with open arms.", "Signe", "hug", "Torben"),
    ("Maelle greets Bastien with a cheery hello.", "Maelle", "wave", "Bastien"),
])
def test_a_greeting_is_what_it_is_done_with(nlp, scenes, plot, who, action, partner):
    """'greets him with a nod' was the handshake 'greets him' alone plays (session 12: a nod at him)."""
    orders = orders_of(plot, scenes["living_room"], CAST)
    done = [(o.action, o.partner) for o in orders.characters[who] if o.kind in ("act", "interact")]
    assert (action, partner) in done and "handshake" not in {a for a, _ in done}, done


def test_a_greeting_with_what_no_clip_plays_is_an_unknown_action(nlp, scenes):
    """'greets him with a smile': no smile clip; an unknown action at him, never a handshake (was one)."""
    orders = orders_of("Konrad walks in. Maelle greets him with a warm smile.", scenes["living_room"], CAST)
    assert not _interactions(orders, "Maelle")
    unknown = [o for o in orders.characters["Maelle"] if o.kind == "act" and o.action is None]
    assert unknown and "smile" in unknown[0].text and unknown[0].partner == "Konrad"
    assert any(r.rule == "unknown-action" and r.character == "Maelle" for r in orders.repairs)


@pytest.mark.parametrize("plot, scene, who, action", [
    ("Ulrike sits in the armchair. Wiktor sings and Ulrike gives him a big round of applause.", "living_room", "Ulrike",
     "clap"),  # was: a hand-over of the 'round'
    ("Bastien sits on the bed and gives his brother a ring.", "bedroom", "Bastien", "phone"),  # was: unknown
    ("Ilse is reading by the window. The phone rings and she answers it.", "living_room", "Ilse", "phone"),  # was: nothing
    ("Konrad sits in the armchair and leafs through the newspaper.", "living_room", "Konrad", "read"),  # was: unknown
    ("Maelle fetches a latte.", "cafe", "Maelle", "pick_up"),  # was: unknown
])
def test_more_noun_forms_of_acts(nlp, scenes, plot, scene, who, action):
    orders = orders_of(plot, scenes[scene], CAST)
    assert action in _acts(orders, who)
    assert not _interactions(orders, who)


def test_a_ring_given_to_one_in_the_scene_is_handed_over(nlp, scenes):
    orders = orders_of("Torben gives Ilse a ring.", scenes["living_room"], CAST)
    assert _interactions(orders, "Torben") == [("hand_over", "Ilse")]


def test_a_nap_is_a_lie_where_it_is_taken(nlp, scenes):
    """'has a nap on the bed' was nothing: a lie on the bed."""
    orders = orders_of("Wiktor has a quick nap on the bed.", scenes["bedroom"], CAST)
    assert [(o.kind, o.target) for o in orders.characters["Wiktor"] if o.kind in ("lie", "start")][-1][1] == "bed"
    assert any(o.kind == "lie" or o.kind == "start" and o.pose == "lie" for o in orders.characters["Wiktor"])


def test_a_fetched_drink_is_picked_up_at_the_counter(nlp, scenes):
    orders = orders_of("Signe sits at a table. Torben fetches an espresso.", scenes["cafe"], CAST)
    assert [(o.action, o.target) for o in orders.characters["Torben"] if o.kind == "act"] == [("pick_up", "counter")]


def test_a_verb_read_as_a_plural_noun_is_still_an_unknown_action(nlp, scenes):
    """'sits on the sofa and buries her face in her hands': 'buries' read as a noun ('burie') was dropped."""
    orders = orders_of("Ilse sits on the sofa and buries her face in her hands.", scenes["living_room"], CAST)
    unknown = [o.text for o in orders.characters["Ilse"] if o.kind == "act" and o.action is None]
    assert unknown and "buries" in unknown[0]
    # its words, though the parse hangs them on the sit (was: 'buries' alone)
    assert "her face in her hands" in unknown[0]


@pytest.mark.parametrize("plot, scene, who", [
    ("Konrad drinks up and takes his leave.", "living_room", "Konrad"),  # was: unknown 'takes his leave'
    ("Maelle nods to Bastien and withdraws.", "living_room", "Maelle"),  # was: unknown 'withdraws'
    ("Torben wheels his bike out of the room.", "living_room", "Torben"),  # was: unknown
    ("Ulrike lugs her bag out of the door.", "bedroom", "Ulrike"),  # was: unknown at the door
])
def test_leaving_idioms_leave(nlp, scenes, plot, scene, who):
    orders = orders_of(plot, scenes[scene], CAST)
    assert [o.kind for o in orders.characters[who]][-1] == "leave"
    assert not [o.text for o in orders.characters[who] if o.kind == "act" and o.action is None
                and ("leave" in o.text or "withdraw" in o.text or "out of" in o.text)]


def test_retreating_to_a_place_is_a_walk_there(nlp, scenes):
    orders = orders_of("Signe retreats to the bookshelf.", scenes["living_room"], CAST)
    assert [(o.kind, o.target) for o in orders.characters["Signe"]] == [("walk", "bookshelf")]


@pytest.mark.parametrize("plot", [
    "Wiktor watches the snow from the window.",
    "Ilse walks in and watches the traffic.",  # was: a look at nothing
    "Konrad looks out at the street.",  # was: a look at nothing
])
def test_what_is_seen_outside_is_a_look_out_of_the_window(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"], CAST)
    who = plot.split()[0]
    rows = orders.characters[who]
    assert "look_window" in _acts(orders, who)
    assert any(o.target == "window" for o in rows), [(o.kind, o.target) for o in rows]


def test_an_outburst_of_laughing_is_no_exit(nlp, scenes):
    """'bursts out laughing' left the room ('burst out' a dash out): an unknown action where she is."""
    orders = orders_of("Maelle reads the letter and bursts out laughing.", scenes["living_room"], CAST)
    assert "leave" not in [o.kind for o in orders.characters["Maelle"]]
    assert any(o.kind == "act" and o.action is None and "burst" in o.text for o in orders.characters["Maelle"])


def test_a_seated_act_from_a_seat_is_done_sitting_there(nlp, scenes):
    """'cheers from the armchair' stood by the armchair (was: a standing start there)."""
    orders = orders_of("Bastien whoops from the armchair.", scenes["living_room"], CAST)
    first = orders.characters["Bastien"][0]
    assert (first.kind, first.target, first.pose) == ("start", "armchair", "sit")
    assert "cheer" in _acts(orders, "Bastien")


def test_finishing_an_activity_is_doing_it(nlp, scenes):
    """'finishes vacuuming' was nothing: an unknown action named; 'finishes reading' a read."""
    orders = orders_of("Torben finishes vacuuming and sits down on the bed.", scenes["bedroom"], CAST)
    assert any(o.kind == "act" and o.action is None and "vacuuming" in o.text for o in orders.characters["Torben"])
    orders = orders_of("Torben finishes reading and gets up.", scenes["living_room"], CAST)
    assert "read" in _acts(orders, "Torben")


def test_an_unknown_act_in_bed_is_done_lying_in_it(nlp, scenes):
    """'rolls over in bed': lying in it (was: sitting on the bed)."""
    orders = orders_of("Ilse wakes up and rolls over in bed.", scenes["bedroom"], CAST)
    rows = orders.characters["Ilse"]
    assert any(o.kind == "lie" and o.target == "bed" or o.kind == "start" and o.pose == "lie" for o in rows)
    assert not any(o.kind == "sit" for o in rows)
