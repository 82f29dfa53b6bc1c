"""Vocabulary of session 10 (issue 13, helper lexicon): nothing a character does is dropped silently, and
word families the parser did not know. Each case was wrong on main 1682180 (the comment says how)."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Amalia": "female", "Crispin": "male", "Matteo": "male", "Horace": "male", "Sigrid": "female",
        "Ignatia": "female", "Hamid": "male", "Rasmus": "male", "Thorvald": "male", "Kasimir": "male",
        "Oswin": "male", "Hildegard": "female", "Benedikt": "male", "Halima": "female", "Lothar": "male",
        "Renata": "female", "Gunhild": "female", "Valeska": "female", "Hesper": "female", "Bronwen": "female",
        "Tiernan": "male"}


def _scene(plot: str) -> str:
    if "counter" in plot or "a table" in plot:
        return "cafe"
    return "bedroom" if any(word in plot for word in ("bed", "desk", "wardrobe")) else "living_room"


def _lines(orders, name: str) -> list:
    return [r for r in orders.repairs if r.character == name and r.rule in ("unknown-action", "not-played")]


# (plot, who, rule, words): every one of these clauses gave no order and no line on main 1682180
DROPPED = [
    ("Amalia shoves Crispin. He stumbles back, then shoves her back.", "Crispin", "unknown-action", "stumbles back"),
    ("Matteo gives a thumbs up.", "Matteo", "unknown-action", "gives a thumbs up"),
    ("Horace shuffles a deck of cards.", "Horace", "unknown-action", "shuffles a deck of cards"),
    ("Worried, Sigrid walks up and down the room.", "Sigrid", "unknown-action", "walks up and down the room"),
    ("Matteo apologises to Sigrid.", "Matteo", "not-played", "apologises to Sigrid"),
    ("Hamid tells a joke. Sigrid laughs.", "Hamid", "not-played", "tells a joke"),
    ("Sigrid pretends to sleep on the sofa.", "Sigrid", "not-played", "pretends to sleep on the sofa"),
    ("Hearing the doorbell, Ignatia walks to the door.", "Ignatia", "not-played", "Hearing the doorbell"),
    ("Sigrid hands Matteo the keys. He thanks her and leaves.", "Matteo", "not-played", "thanks her"),
    ("Sigrid sits on the sofa and hums to herself.", "Sigrid", "not-played", "hums"),  # was: unknown
    ("Sigrid takes a photo of the plant.", "Sigrid", "unknown-action", "takes a photo of the plant"),  # was: nothing
]


@pytest.mark.parametrize("plot, who, rule, words", DROPPED)
def test_a_clause_that_makes_no_order_says_so(nlp, scenes, plot, who, rule, words):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    lines = _lines(orders, who)
    assert [(r.rule, words in r.message) for r in lines] == [(rule, True)]  # was: [] (nothing said)
    if rule == "unknown-action":
        # the writer's words are kept on an unknown action, never replaced by a library one
        assert [o.text for o in orders.characters[who] if o.kind == "act" and o.action is None] == [words]
        assert "closest:" in lines[0].message


@pytest.mark.parametrize("plot", [
    "Amy walks over and sits down next to Jack, who is on the sofa.",
    "Once Amy has sat down on the sofa, Jack walks to the window.",
    "Jack comes into the cafe and heads for the counter.",
    "A waiter named Luis is waiting behind the counter. Amy walks in and goes up to him.",
    "The scene opens on Amy, seated on the sofa. Jack walks in and hands her a book.",
    "Jack keeps dozing in the armchair while Amy reads on the sofa.",
    '"Hello!" Amy says, and she waves at Jack.',
])
def test_clauses_another_order_plays_are_not_reported(nlp, scenes, plot):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert [r.message for r in orders.repairs if r.rule == "unknown-action"
            or r.rule == "not-played" and "says" not in r.message] == []


# (plot, who, action, partner): a word family each, read as the writer meant on this branch
@pytest.mark.parametrize("plot, who, action, partner", [
    ("Rasmus boots Thorvald in the shin.", "Rasmus", "kick", "Thorvald"),  # was: unknown 'boots'
    ("Kasimir decks Oswin.", "Kasimir", "punch", "Oswin"),  # was: unknown 'decks Oswin'
    ("Benedikt sits on the sofa. Hildegard consoles him.", "Hildegard", "side_hug", "Benedikt"),  # was: pat_shoulder
    ("Tiernan sits on the sofa. Bronwen snuggles up to him.", "Bronwen", "hug", "Tiernan"),  # was: unknown
    ("Rasmus backhands Thorvald.", "Rasmus", "slap", "Thorvald"),  # was: unknown
    ("Bronwen and Tiernan gossip on the sofa.", "Bronwen", "talk", "Tiernan"),  # was: unknown
    ("Kasimir and Oswin wrestle by the bookshelf.", "Kasimir", "punch", "Oswin"),  # was: unknown
])
def test_two_person_words(nlp, scenes, plot, who, action, partner):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert (action, partner) in [(o.action, o.partner) for o in orders.characters[who] if o.kind == "interact"]


@pytest.mark.parametrize("plot, who, action", [
    ("Halima sits at the desk and jots down a few notes.", "Halima", "write"),  # was: unknown 'jots'
    ("Sigrid glares at Matteo.", "Sigrid", "look"),  # was: unknown 'glares'
    ("Sigrid walks in and surveys the room.", "Sigrid", "look_around"),  # was: unknown
    ("Matteo dials a number and waits by the door.", "Matteo", "phone"),  # was: unknown 'dials a number'
    ("Sigrid inspects the bookshelf.", "Sigrid", "look"),  # was: unknown
    ("Sigrid motions towards the door.", "Sigrid", "point"),  # was: unknown
    ("Sigrid snatches the remote from the coffee table.", "Sigrid", "pick_up"),  # was: unknown
])
def test_one_person_words(nlp, scenes, plot, who, action):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    assert action in [o.action for o in orders.characters[who] if o.kind == "act"]


@pytest.mark.parametrize("plot, who, kind, target, fast", [
    ("Lothar shambles over to the wardrobe.", "Lothar", "walk", "wardrobe", False),  # was: started there
    ("Renata darts over to the counter.", "Renata", "walk", "counter", True),  # was: started there
    ("Gunhild potters over to the bookshelf.", "Gunhild", "walk", "bookshelf", False),  # was: started there
    ("Hesper edges towards the window.", "Hesper", "walk", "window", False),  # was: started there
    ("Valeska legs it out of the door.", "Valeska", "leave", "door", True),  # was: started there
    ("Sigrid walks stealthily to the window.", "Sigrid", "walk", "window", False),  # was: an ordinary walk
    ("Sigrid walks over to the plant at a snail's pace.", "Sigrid", "walk", "plant", False),  # was: ordinary
    ("Sigrid walks over to the lamp, taking her time.", "Sigrid", "walk", "lamp", False),  # was: ordinary
    ("Sigrid walks to the window at full speed.", "Sigrid", "walk", "window", True),  # was: ordinary
])
def test_ways_of_walking_say_their_pace(nlp, scenes, plot, who, kind, target, fast):
    orders = orders_of(plot, scenes[_scene(plot)], CAST)
    (way,) = [o for o in orders.characters[who] if o.kind == kind and o.target == target]
    assert way.pace is not None and (way.pace > 1.0) == fast
