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
