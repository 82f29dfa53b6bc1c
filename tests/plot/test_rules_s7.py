"""Parser rules of session 7 (issue 13), found by the sound-plot generator (tests/plot/sound_plots.py) and the
fresh probes (tests/plot/dev_probes_s7): manner asides between a subject and its verb, and the one who acts
on someone "and leaves". Each was wrong before."""

import pytest

from pipeline.plot.asides import drop_asides
from test_rules_s4 import interactions, orders_of


@pytest.mark.parametrize("text, plain", [
    ("AMY (furious) slaps JACK.", "AMY slaps JACK."),
    ("Amy, smiling, enters.", "Amy enters."),
    ("AMY enters. (Beat.) She sits.", "AMY enters. Beat. She sits."),  # a sentence of its own keeps its place
    ("Jack (hurrying) crosses to the door.", "Jack, hurrying, crosses to the door."),  # a pace stays
    ("Jack (to himself) crosses.", "Jack, to himself, crosses."),
    ("Iker, still in bed, yawns.", "Iker, still in bed, yawns."),  # an opening state stays
    ("Tom, her husband, walks in.", "Tom, her husband, walks in."),  # who Tom is stays
    ("Jack, meanwhile, sits.", "Jack, meanwhile, sits."),  # a timing word stays
    ("Jack, Amy and Tom enter.", "Jack, Amy and Tom enter."),  # a list of names
])
def test_manner_asides_are_taken_out(text, plain):
    assert drop_asides(text) == plain


def kinds(orders, name):
    return [(o.kind, o.target) for o in orders.characters[name]]


def test_an_aside_no_longer_hides_the_verb(nlp, scenes):
    living = scenes["living_room"]
    orders = orders_of("AMY (furious) slaps JACK.", living)  # was: both idle
    assert interactions(orders, "Amy") == [("slap", "Jack", "actor")]
    orders = orders_of("Jack (beat) crosses to the lamp.", living)  # was: Jack idles
    assert kinds(orders, "Jack") == [("walk", "lamp")]
    orders = orders_of("Amy, smiling, enters and sits on the sofa.", living)  # was: no entrance
    assert kinds(orders, "Amy") == [("start", "door"), ("walk", "sofa"), ("sit", "sofa")]
    orders = orders_of("AMY enters. (Beat.) She sits on the sofa.", living)  # was: a character "Beat"
    assert set(orders.characters) == {"Amy"} and kinds(orders, "Amy")[-1] == ("sit", "sofa")
    assert orders.characters["Amy"][-1].sentence == 2  # the writer's numbering


@pytest.mark.parametrize("plot", ["Amy hugs Jack and leaves.", "Amy hugs Jack, then leaves.",
                                  "Amy kisses Jack and leaves."])
def test_who_acts_on_someone_and_leaves_is_the_one_who_leaves(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"])  # was: Jack left
    assert kinds(orders, "Amy")[-1] == ("leave", "door")
    assert all(o.kind != "leave" for o in orders.characters["Jack"])


@pytest.mark.parametrize("plot, leaver", [("Amy hugs Jack and Tom leaves.", "Tom"),
                                          ("When Amy waves, Jack waves back.", None),
                                          ("Mia waves at Tom, and after a pause he nods.", None)])
def test_a_named_subject_after_the_action_keeps_its_verb(nlp, scenes, plot, leaver):
    orders = orders_of(plot, scenes["living_room"])
    leavers = [name for name, rows in orders.characters.items() if any(o.kind == "leave" for o in rows)]
    assert leavers == ([leaver] if leaver else [])
    if "nods" in plot:
        assert [o.action for o in orders.characters["Tom"] if o.kind == "act"] == ["nod"]  # not Mia's
