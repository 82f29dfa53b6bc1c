"""What is handed over may be a pronoun: 'picks up a book and gives it to Amy' is a hand-over to Amy, as 'hands it to
Amy' was (issue 13: it was an unknown action and Amy idled)."""
import pytest

from tests.plot.test_fidelity_examples import interactions, orders_of


@pytest.mark.parametrize("plot, actor, receiver", [
    ("Jack picks up a book and gives it to Amy.", "Jack", "Amy"),
    ("Amy finds the keys and brings them to Jack.", "Amy", "Jack"),
])
def test_a_thing_given_as_a_pronoun_is_handed_over(nlp, scenes, plot, actor, receiver):
    orders = orders_of(plot, scenes["living_room"])
    assert interactions(orders, actor) == [("hand_over", receiver, "actor")]
    assert interactions(orders, receiver) == [("hand_over", actor, "receiver")]
