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
