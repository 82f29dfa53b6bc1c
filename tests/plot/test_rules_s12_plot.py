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


@pytest.mark.parametrize("scene, plot, seat", [
    # was: on the sofa beside him (the seat of the one faced)
    ("living_room", "Pim is on the sofa. Rhoswen comes in and sits opposite him.", "armchair"),
    ("living_room", "Pim is on the sofa. Rhoswen sits across from him.", "armchair"),
    ("bedroom", "Pim is sitting on the bed. Rhoswen sits down opposite him.", "chair"),
])
def test_sitting_opposite_someone_takes_another_seat(nlp, scenes, scene, plot, seat):
    orders = orders_of(plot, scenes[scene], {"Pim": "male", "Rhoswen": "female"})
    assert [t for k, t in rows(orders, "Rhoswen") if k == "sit"] == [seat]


def test_sitting_next_to_someone_still_shares_the_sofa(nlp, scenes):
    # a guard (passes before too)
    orders = orders_of("Pim is on the sofa. Rhoswen sits next to him.", scenes["living_room"], {"Pim": "male"})
    assert [t for k, t in rows(orders, "Rhoswen") if k == "sit"] == ["sofa"]


def test_tiptoeing_past_someone_is_not_done_to_them(nlp, scenes):
    # was: the tiptoe's partner was Joe (aimed at him, not the door)
    orders = orders_of("Joe is asleep on the sofa. Wenna tiptoes past him to the door.", scenes["living_room"],
                       {"Joe": "male", "Wenna": "female"})
    tiptoe = [o for o in orders.characters["Wenna"] if o.action == "tiptoe"]
    assert [(o.target, o.partner) for o in tiptoe] == [("door", None)]


@pytest.mark.parametrize("plot", [
    "Tom looks out of the window. Maya joins him at the window.",
    "Tom stands by the window. Maya walks over to the window and hugs him.",
    "Tom walks to the window, then to the sofa, then back to the window.",
])
def test_the_window_is_one_window_in_a_room_with_two(nlp, plot):
    # was: each order drew its own instance (the look at one window, the walk back to the other)
    from pipeline.plot.labels import SceneLabels
    from pipeline.plot.module import ground, make_orders
    from pipeline.seeding import seeded_rng
    labels = SceneLabels({"window": ["Window_01", "Window_02"], "sofa": ["Sofa"], "door": ["Door"]},
                         {"Window_01": (0.0, 2.0), "Window_02": (8.0, 2.0), "Sofa": (2.0, 3.0), "Door": (4.0, 0.0)})
    for seed in range(4):
        orders = make_orders(plot, {"Tom": "male", "Maya": "female"}, "offline", None, labels,
                             seeded_rng(seed, "orders", "plot"), "none")
        picks = ground(orders, labels, lambda name, index: seeded_rng(seed, "orders", name, index))
        windows = {pick for name in picks for order, pick in zip(orders.characters[name], picks[name])
                   if order.target == "window"}
        assert len(windows) == 1, (seed, windows)


def test_two_sitters_on_chairs_still_draw_a_chair_each(nlp, scenes):
    # a guard: seats are not shared between characters
    from pipeline.plot.labels import SceneLabels
    from pipeline.plot.module import ground, make_orders
    from pipeline.seeding import seeded_rng
    labels = SceneLabels({"chair": ["Chair_01", "Chair_02"], "door": ["Door"]})
    orders = make_orders("Tom sits on a chair. Maya sits on a chair too.", {"Tom": "male", "Maya": "female"},
                         "offline", None, labels, seeded_rng(0, "orders", "plot"), "none")
    picks = ground(orders, labels, lambda name, index: seeded_rng(0, "orders", name, index))
    seats = [pick for name in picks for order, pick in zip(orders.characters[name], picks[name]) if order.kind == "sit"]
    assert len(seats) == 2


@pytest.mark.parametrize("plot", [
    "Will wipes the counter. Amy comes in.",  # was: Will nothing ("wipes" is no action the lexicon knows)
    "Will is at the counter. He waves at Amy.",  # was: Will nothing, the wave Amy's alone
    "Will, who is behind the counter, waves at Amy.",
])
def test_will_opening_a_sentence_before_a_finite_verb_is_a_name_without_a_cast(nlp, scenes, plot):
    orders = orders_of(plot, scenes["cafe"], {})
    assert orders.characters["Will"][0].kind == "start" and orders.characters["Will"][0].target == "counter"


@pytest.mark.parametrize("plot", ["Will you sit down? Amy asks Tom. Tom sits down.",
                                  "Tom waits by the window. Hope fades as the minutes pass."])
def test_a_modal_or_a_thing_opening_a_sentence_is_no_name(nlp, scenes, plot):
    # a guard (passes before too)
    orders = orders_of(plot, scenes["cafe"], {})
    assert "Will" not in orders.characters and "Hope" not in orders.characters


@pytest.mark.parametrize("plot, entering, host", [
    # was: Tiago no entrance (he stood where the hug put him)
    ("Orla goes to the door and lets Tiago in. They hug.", "Tiago", "Orla"),
    ("Tiago is let in by Orla.", "Tiago", "Orla"),  # was: nothing for either
    ("Orla lets herself in and sits on the sofa.", "Orla", None),  # a guard (passes before too)
])
def test_one_let_in_enters_by_the_door(nlp, scenes, plot, entering, host):
    orders = orders_of(plot, scenes["living_room"], {"Orla": "female", "Tiago": "male"})
    first = orders.characters[entering][0]
    assert (first.kind, first.target, first.action) == ("start", "door", "enter")
    if host is not None:
        assert "door" in [o.target for o in orders.characters[host]]


@pytest.mark.parametrize("plot, name", [
    ("Petra picks up her bag and makes her way out.", "Petra"),  # was: no leave
    ("Anwar sees himself out.", "Anwar"),  # was: nothing
    ("Tiago sees Orla out.", "Orla"),  # was: nothing
])
def test_rarer_exits_leave(nlp, scenes, plot, name):
    orders = orders_of(plot, scenes["living_room"], {"Petra": "female", "Anwar": "male", "Orla": "female", "Tiago": "male"})
    assert orders.characters[name][-1].kind == "leave"


@pytest.mark.parametrize("scene, plot, name, seat", [
    ("cafe", "Fintan gets up from his table and heads for the exit.", "Fintan", "chair"),  # was: standing at the table
    ("bedroom", "Maelle gets up from the desk and stretches.", "Maelle", "chair"),
    ("bedroom", "Sat at the desk, Oisin types an email.", "Oisin", "chair"),  # was: nothing ('Sat' read as a name)
    ("living_room", "Hamza, on the sofa, and Lucie, in the armchair, are watching TV.", "Hamza", "sofa"),  # was: standing
    ("living_room", "They are both watching TV: Britta on the sofa, Obi in the armchair.", "Obi", "armchair"),
    ("cafe", "Teodor, busy behind the counter, doesn't see Gwen come in.", "Teodor", "counter"),  # was: no start
])
def test_where_an_aside_or_a_getting_up_puts_someone_is_their_start(nlp, scenes, scene, plot, name, seat):
    cast = {"Fintan": "male", "Maelle": "female", "Oisin": "male", "Hamza": "male", "Lucie": "female",
            "Britta": "female", "Obi": "male", "Teodor": "male", "Gwen": "female"}
    orders = orders_of(plot, scenes[scene], cast)
    first = orders.characters[name][0]
    assert (first.kind, first.target) == ("start", seat)
    assert first.pose == ("stand" if seat == "counter" else "sit")


@pytest.mark.parametrize("plot, name, first, seat", [
    # was: Henk nothing, Lotte walked to the sofa (the passive's subject read as the one joining)
    ("Lotte is joined on the sofa by Henk.", "Henk", None, "sofa"),
    ("Lotte is joined on the sofa by Henk.", "Lotte", ("start", "sofa"), None),
    # was: Liv walked to the sofa and stood there
    ("Emil sits on the sofa. Liv comes over and joins him on the sofa.", "Liv", None, "sofa"),
    # was: a hand-over (taking the seat from her)
    ("Tuva is in the armchair. Bjarne takes the seat across from her on the sofa.", "Bjarne", None, "sofa"),
    # was: Desmond nothing (the parse makes 'himself' the subject of 'in')
    ("Faith was on the sofa when Desmond let himself in through the front door.", "Desmond", ("start", "door"), None),
])
def test_joining_on_a_seat_and_letting_oneself_in(nlp, scenes, plot, name, first, seat):
    cast = {"Lotte": "female", "Henk": "male", "Emil": "male", "Liv": "female", "Tuva": "female", "Bjarne": "male",
            "Faith": "female", "Desmond": "male"}
    orders = orders_of(plot, scenes["living_room"], cast)
    if first is not None:
        assert (orders.characters[name][0].kind, orders.characters[name][0].target) == first
    if seat is not None:
        assert ("sit", seat) in rows(orders, name)
    assert not any(o.kind == "interact" for o in orders.characters[name])


def test_will_and_another_name_opening_a_sentence_are_both_names(nlp, scenes):
    # was: Will nothing without a cast ('Will and June are on the sofa': only June sat)
    orders = orders_of("Will and June are on the sofa watching TV. June gets up and goes to the window.",
                       scenes["living_room"], {})
    assert (orders.characters["Will"][0].kind, orders.characters["Will"][0].target) == ("start", "sofa")


@pytest.mark.parametrize("plot, start", [
    ("Bo leaves. Yara stays put.", None),  # was: an unknown act 'put' after the stay
    ("Yara stays put on the sofa while Bo paces.", "sofa"),  # was: no start on the sofa, an unknown act
])
def test_staying_put_is_a_stay_and_nothing_else(nlp, scenes, plot, start):
    orders = orders_of(plot, scenes["living_room"], {"Bo": "male", "Yara": "female"})
    yara = orders.characters["Yara"]
    assert not any(o.kind == "act" for o in yara) and yara[-1].kind == "stay"
    if start is not None:
        assert (yara[0].kind, yara[0].target) == ("start", start)


@pytest.mark.parametrize("scene, plot, name, then", [
    # was: Chidi started on the sofa (no entrance: 'walks' read as a noun after 'in')
    ("living_room", "Adaeze is on the sofa. The door opens and in walks Chidi. He sits down beside her.", "Chidi", "sofa"),
    ("living_room", "In comes Chidi, soaking wet.", "Chidi", None),  # was: nothing
    # was: a walk to the bed, no entrance
    ("bedroom", "Solveig sits at the desk. Into the bedroom walks Ivar, who stops at the foot of the bed.", "Ivar", "bed"),
])
def test_an_inverted_entrance_is_an_entrance(nlp, scenes, scene, plot, name, then):
    orders = orders_of(plot, scenes[scene], {"Adaeze": "female", "Chidi": "male", "Solveig": "female", "Ivar": "male"})
    first = orders.characters[name][0]
    assert (first.kind, first.target, first.action) == ("start", "door", "enter")
    if then is not None:
        assert then in [o.target for o in orders.characters[name][1:]]


def test_an_inverted_exit_leaves(nlp, scenes):
    orders = orders_of("Adaeze waves. Out goes Tom.", scenes["living_room"], {"Adaeze": "female", "Tom": "male"})
    assert orders.characters["Tom"][-1].kind == "leave"  # a guard (passes before too)
