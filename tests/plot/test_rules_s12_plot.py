"""Parser rules of session 12 (issue 13, helper plot): where characters start, go, stay and end, found by the probes
of tests/plot/dev_probes_s12. Each case failed on the main before its rule (the comment says how)."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Odile": "female", "Bram": "male", "Suvi": "female", "Ennis": "male"}


def rows(orders, name):
    return [(o.kind, o.target) for o in orders.characters[name]]


@pytest.mark.parametrize("scene, plot, name, place, then", [
    ("cafe", "Odile leaves her cup on the counter and walks over to the window.", "Odile", "counter", ("walk", "window")),
    ("bedroom", "Bram leaves the book on the nightstand, then lies down on the bed.", "Bram", "nightstand", ("lie", "bed")),
    ("living_room", "Suvi leaves her umbrella by the lamp and sits beside Ennis on the sofa.", "Suvi", "lamp", ("sit", "sofa")),
    ("living_room", "Suvi leaves her keys at the door and sits down.", "Suvi", "door", ("sit", None)),
])
def test_leaving_a_thing_somewhere_puts_it_down_there(nlp, scenes, plot, scene, name, place, then):
    orders = orders_of(plot, scenes[scene], CAST)
    acts = [(o.action, o.target) for o in orders.characters[name] if o.kind == "act"]
    assert acts == [("put_down", place)]  # was: a leave, and the walk / lie / sit after it dropped
    assert not any(o.kind == "leave" for o in orders.characters[name])
    kind, target = then
    assert any(k == kind and (target is None or t == target) for k, t in rows(orders, name))


@pytest.mark.parametrize("plot", ["Suvi leaves the room.", "Suvi leaves Ennis on the sofa and walks out.",
                                  "Suvi leaves the room by the door."])
def test_leaving_a_place_or_a_person_is_still_an_exit(nlp, scenes, plot):
    # a guard (passes before too): nothing is put down when the room or a person is what is left
    orders = orders_of(plot, scenes["living_room"], CAST)
    assert orders.characters["Suvi"][-1].kind == "leave"
    assert not any(o.kind == "act" for o in orders.characters["Suvi"])
