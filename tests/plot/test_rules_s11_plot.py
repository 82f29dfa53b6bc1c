"""Parser rules of session 11 (issue 13, helper plot): where characters start, enter, stay, go and end, found by
the probes of tests/plot/dev_probes_s11. Each case failed on the main before its rule (the comment says how)."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Alf": "male", "Inga": "female", "Tarik": "male", "Runa": "female"}


def rows(orders, name):
    return [(o.kind, o.target) for o in orders.characters[name]]


@pytest.mark.parametrize("plot, where, seat", [
    ("Alf never leaves the window. Inga paces around the room.", "window", None),
    ("Alf is on the sofa. He doesn't get off the sofa when Inga comes in.", None, "sofa"),
    ("Alf does not move from the armchair.", None, "armchair"),
])
def test_one_who_never_leaves_stays_the_whole_shot(nlp, scenes, plot, where, seat):
    orders = orders_of(plot, scenes["living_room"], CAST)
    alf = orders.characters["Alf"]
    assert not any(o.kind in ("leave", "stand", "walk") for o in alf)  # was: a leave, a stand, a walk
    assert alf[0].kind == "start" and alf[0].target == (where or seat) and alf[0].pose == ("sit" if seat else "stand")
    assert alf[-1].kind == "stay" and alf[-1].hold


@pytest.mark.parametrize("plot", ["Inga does not sit down.", "Inga never sits on the sofa.",
                                  "Inga doesn't hug Alf.", "Alf is by the window. Inga does not walk over to him."])
def test_an_action_said_not_to_happen_is_not_played(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"], CAST)
    assert not any(o.kind in ("sit", "walk", "interact") for o in orders.characters["Inga"])  # was: played
    assert any(r.rule == "not-played" and r.character == "Inga" for r in orders.repairs)


def test_not_until_is_done_after(nlp, scenes):
    # a guard (passes before too): "doesn't sit down until Runa has left" is a sit after her leave
    orders = orders_of("Tarik doesn't sit down until Runa has left the room.", scenes["living_room"], CAST)
    assert [o.kind for o in orders.characters["Tarik"]][-1] == "sit"


@pytest.mark.parametrize("plot, entering, leaving", [
    ("INT. CAFE - DAY. Amy wipes the counter. Enter Jack, out of breath.", ["Jack"], []),
    ("Amy sits in the armchair. Jack bows to her. Exit Jack.", [], ["Jack"]),
    ("ENTER JACK and AMY. They hug. EXIT AMY.", ["Jack", "Amy"], ["Amy"]),
])
def test_a_screenplays_enter_and_exit_are_an_entrance_and_a_leave(nlp, scenes, plot, entering, leaving):
    orders = orders_of(plot, scenes["cafe"], CAST)
    for name in entering:  # was: nothing (Jack idled)
        assert orders.characters[name][0].kind == "start" and orders.characters[name][0].action == "enter"
    for name in leaving:  # was: no leave
        assert orders.characters[name][-1].kind == "leave"


@pytest.mark.parametrize("plot, starts", [
    # was: both in the armchair (the first clause's place served every name)
    ("We see Jack on the sofa and Amy asleep in the armchair.", {"Jack": ("sofa", "sit"), "Amy": ("armchair", "sit")}),
    # was: sitting (the "asleep" the parse hangs on the verb was not read)
    ("The scene opens with Jack asleep on the sofa. Amy comes in.", {"Jack": ("sofa", "lie")}),
    # was: Tom nowhere (read as the subject of "asleep")
    ("We find Tom and Amy asleep on the couch.", {"Tom": ("sofa", "lie"), "Amy": ("sofa", "lie")}),
])
def test_a_narrator_shows_each_character_where_the_words_after_their_name_say(nlp, scenes, plot, starts):
    orders = orders_of(plot, scenes["living_room"], CAST)
    for name, (target, pose) in starts.items():
        first = orders.characters[name][0]
        assert (first.kind, first.target, first.pose) == ("start", target, pose)
