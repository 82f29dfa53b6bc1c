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
    ("Matteo says hello to Sigrid.", "Matteo", "not-played", "says hello to Sigrid"),
    ("Hamid tells a joke. Sigrid laughs.", "Hamid", "not-played", "tells a joke"),
    ("Sigrid pretends to sleep on the sofa.", "Sigrid", "not-played", "pretends to sleep on the sofa"),
    ("Hearing the doorbell, Ignatia walks to the door.", "Ignatia", "not-played", "Hearing the doorbell"),
    ("Sigrid hands Matteo the keys. He thanks her and leaves.", "Matteo", "not-played", "thanks her"),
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
