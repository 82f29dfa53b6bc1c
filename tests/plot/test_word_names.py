"""Given names that are also words ("Will", "Hope", "May", "Rose", "Summer") are characters where the plot uses them as
names, without a --cast (issue 13: 'Will hugs Grace.' gave Grace alone, 'Rose waves at her.' lost Rose, 'May walks in
and hugs June.' named nobody). Where they are words they stay words."""
import pytest

from pipeline.plot.parser import word_names_used


@pytest.mark.parametrize("plot, names", [
    ("Will hugs Grace.", {"Will": "male"}),
    ("Hope sits on the sofa. Rose waves at her.", {"Hope": "female", "Rose": "female"}),
    ("May walks in and hugs June.", {"May": "female", "June": "female"}),
    ("Jack slaps Summer.", {"Summer": "female"}),
    ("INT. KITCHEN - DAY\nBill kisses Ivy.", {"Bill": "male", "Ivy": "female"}),
])
def test_word_names_used_as_names_are_found_with_their_gender(plot, names):
    assert word_names_used(plot, {}) == names


@pytest.mark.parametrize("plot", ["Will you sit down, Jack?", "Jack picks a rose.", "May I come in?",
                                  "Amy hopes Jack will come.", "Jack gives her the Rose."])
def test_the_same_words_as_words_are_no_names(plot):
    assert word_names_used(plot, {}) == {}


def test_the_cast_decides_its_own_names():
    assert word_names_used("Will hugs Grace.", {"Will": "female"}) == {}


def test_orders_give_each_word_name_its_part(nlp, scenes):
    from tests.plot.test_fidelity_examples import interactions, orders_of

    orders = orders_of("Will hugs Grace. Then Rose slaps him.", scenes["living_room"])
    assert interactions(orders, "Will") == [("hug", "Grace", "actor"), ("slap", "Rose", "receiver")]
