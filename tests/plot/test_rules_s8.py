"""Parser rules of session 8 (issue 13), found by the fresh probes of tests/plot/dev_probes_s8: where a character
is when they do something "from" a place, kin nouns for the one character they can mean, who goes on after
"waits until X leaves, then", an entrance in a trailing "as" clause, one place for two gerunds, desk work done
seated, joining a sitter, being served at the counter, a wave after one who has left, applause and pointing
answered, watching while another acts, "then NAME" objects, more one-way wordings, the seat nearest a desk.
Each was wrong before."""

import pytest

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels
from pipeline.motion.interaction_library import LIBRARY
from pipeline.plot.lexicon import SEAT_AT, SEATED_ACTIONS, SEATED_BESIDE
from pipeline.plot.parser import parse_plot
from test_rules_s4 import interactions, orders_of
from test_rules_s7 import kinds


def first(orders, name):
    order = orders.characters[name][0]
    return order.kind, order.target, order.pose


@pytest.mark.parametrize("plot, name, start", [
    ("Henrik waves to Paula from the armchair.", "Henrik", ("start", "armchair", "sit")),  # was: walked there
    ("Lotte hugs Ugo while Fenna watches from the doorway.", "Fenna", ("start", "door", "stand")),  # was: anywhere
    ("'Hello!' Signe calls, waving at Mads from the doorway.", "Signe", ("start", "door", "stand")),
])
def test_what_is_done_from_a_place_as_a_first_move_starts_there(nlp, scenes, plot, name, start):
    cast = {"Henrik": "male", "Paula": "female", "Lotte": "female", "Ugo": "male", "Fenna": "female",
            "Signe": "female", "Mads": "male"}
    assert first(orders_of(plot, scenes["living_room"], cast), name) == start


def test_what_is_done_from_a_place_later_walks_there(nlp, scenes):
    orders = orders_of("Signe walks to the plant. She waves at Mads from the window.", scenes["living_room"],
                       {"Signe": "female", "Mads": "male"})
    assert kinds(orders, "Signe")[:2] == [("walk", "plant"), ("walk", "window")]


@pytest.mark.parametrize("plot", ["Rosalind is asleep in bed. Teo tiptoes over and tickles his sister.",
                                  "Rosalind is asleep in bed. Teo tickles his friend."])
def test_a_kin_noun_names_the_one_character_it_can_mean(nlp, scenes, plot):
    orders = orders_of(plot, scenes["bedroom"], {"Rosalind": "female", "Teo": "male"})  # was: an OrderError
    assert interactions(orders, "Teo") == [("tickle", "Rosalind", "actor")]


def test_a_kin_noun_two_characters_fit_is_still_an_error(nlp, scenes):
    plot = "Rosalind is asleep in bed. Ada and Teo come in. Teo tickles his sister."
    with pytest.raises(OrderError, match="his sister"):
        parse_plot(plot, {"Rosalind": "female", "Ada": "female", "Teo": "male"}, scenes["bedroom"])


@pytest.mark.parametrize("plot", ["Felix waits for Ada to leave, then sits at the desk.",
                                  "Felix waits until Ada leaves, then sits at the desk."])
def test_who_waits_for_someone_is_the_one_who_goes_on(nlp, scenes, plot):
    orders = orders_of(plot, scenes["bedroom"], {"Ada": "female", "Felix": "male"})  # was: Ada's sit, lost
    assert kinds(orders, "Ada") == [("leave", "door")]
    assert kinds(orders, "Felix")[-1] == ("sit", "chair")


@pytest.mark.parametrize("plot", ["Dario waves at Wen as she comes in.",
                                  "Dario, who is sitting at the table, waves at Wen as she comes in."])
def test_an_entrance_in_a_trailing_as_clause_comes_first(nlp, scenes, plot):
    orders = orders_of(plot, scenes["cafe"], {"Wen": "female", "Dario": "male"})  # was: no start at the door
    assert kinds(orders, "Wen")[:2] == [("start", "door"), ("walk", None)]
    assert interactions(orders, "Wen") == [("wave", "Dario", "receiver")]


def test_two_gerunds_share_the_place_said_once(nlp, scenes):
    orders = orders_of("Greer is stretching and yawning by the window.", scenes["living_room"], {"Greer": "female"})
    assert first(orders, "Greer") == ("start", "window", "stand")  # was: stretched elsewhere, then walked
    assert all(o.kind != "walk" for o in orders.characters["Greer"])


@pytest.mark.parametrize("plot, seated", [("Noor is typing on her laptop at a table.", True),
                                          ("Noor is reading at a table.", True),
                                          ("Noor is stretching at a table.", False)])
def test_desk_work_at_a_table_is_done_seated(nlp, scenes, plot, seated):
    orders = orders_of(plot, scenes["cafe"], {"Noor": "female"})
    assert (first(orders, "Noor") == ("start", "chair", "sit")) == seated


@pytest.mark.parametrize("plot, sits", [("Jack is on the sofa. Amy joins him.", True),
                                        ("Jack sits on the sofa. A moment later, Amy joins him.", True),
                                        ("Jack stands by the window. Amy joins him.", False)])
def test_who_joins_a_sitter_sits_beside_them(nlp, scenes, plot, sits):
    orders = orders_of(plot, scenes["living_room"])
    assert (kinds(orders, "Amy")[-1] == ("sit", "sofa")) == sits


def test_being_served_is_done_at_the_counter(nlp, scenes):
    orders = orders_of("Carla is behind the counter. Benno comes in and orders a coffee.", scenes["cafe"],
                       {"Carla": "female", "Benno": "male"})
    assert kinds(orders, "Benno") == [("start", "door"), ("walk", "counter"), ("act", "counter")]
    orders = orders_of("Amy orders a pizza on the phone.", scenes["living_room"])  # no counter: no walk
    assert kinds(orders, "Amy") == [("act", None)]


def test_a_wave_after_one_who_has_left_is_a_wave_towards_the_door(nlp, scenes):
    orders = orders_of("Soren hugs Yael goodbye and walks out the door. She waves after him.",
                       scenes["living_room"], {"Soren": "male", "Yael": "female"})  # was: dropped
    wave = orders.characters["Yael"][-1]
    assert (wave.kind, wave.action, wave.target) == ("act", "wave", "door")


@pytest.mark.parametrize("plot, answer, answered", [
    ("Ada takes a bow. Felix applauds.", "Felix", ("Ada", 0)),
    ("Ines points at the door. Without a word, Felix walks out.", "Felix", ("Ines", 0)),
    ("Ines points at the window. Felix walks over to it.", "Felix", ("Ines", 0)),
    ("Ines points at the window. Felix walks to the plant.", "Felix", None),
])
def test_applause_and_going_where_one_pointed_answer_it(nlp, scenes, plot, answer, answered):
    orders = orders_of(plot, scenes["living_room"], {"Ada": "female", "Ines": "female", "Felix": "male"})
    assert orders.characters[answer][-1].after == ((answered,) if answered else ())


@pytest.mark.parametrize("plot, watched", [
    ("Amy is on the sofa, reading. Jack watches her from the armchair.", ("Amy", 1)),  # was: after her reading
    ("Amy walks to the window. Jack watches her.", ("Amy", 0)),
])
def test_who_watches_another_does_it_while_they_act(nlp, scenes, plot, watched):
    look = orders_of(plot, scenes["living_room"]).characters["Jack"][-1]
    assert (look.action, look.partner, look.together, look.after) == ("look", "Amy", (watched,), ())


@pytest.mark.parametrize("plot, action", [("Piers hugs Mona, then Gita.", "hug"),
                                          ("Piers high-fives Mona, then Gita.", "high_five")])
def test_a_second_object_after_then_is_done_to_next(nlp, scenes, plot, action):
    orders = orders_of(plot, scenes["living_room"], {"Piers": "male", "Mona": "female", "Gita": "female"})
    assert [(a, p) for a, p, _ in interactions(orders, "Piers")] == [(action, "Mona"), (action, "Gita")]


@pytest.mark.parametrize("plot, action", [("Mona wraps Piers in a big bear hug.", "hug"),  # was: unknown
                                          ("Mona pokes Piers in the ribs.", "push"),
                                          ("Piers is given a book by Mona.", "hand_over")])  # was: nothing
def test_more_wordings_of_one_way_interactions(nlp, scenes, plot, action):
    orders = orders_of(plot, scenes["living_room"], {"Piers": "male", "Mona": "female"})
    assert interactions(orders, "Mona") == [(action, "Piers", "actor")]


@pytest.mark.parametrize("plot, start", [("Mona begins the scene on the sofa.", ("start", "sofa", "sit")),
                                         ("Mona starts the scene by the window.", ("start", "window", "stand")),
                                         ("Mona starts the TV.", ("walk", "tv", None))])
def test_beginning_the_scene_somewhere_is_the_opening(nlp, scenes, plot, start):
    assert first(orders_of(plot, scenes["living_room"], {"Mona": "female"}), "Mona") == start


def test_the_seat_at_a_desk_is_the_one_nearest_it(nlp):
    # a dining chair across the room, an office chair under the desk, a bench at the dining table (lead's studio)
    instances = {"desk": ["Desk"], "dining_table": ["Table"], "dining_chair": ["Chair_1", "Chair_2"],
                 "office_chair": ["Office"], "bench": ["Bench"], "sofa": ["Sofa"], "door": ["Door"]}
    centres = {"Desk": (4.0, 0.5), "Office": (4.0, 1.0), "Table": (0.0, 3.0), "Chair_1": (0.0, 2.3),
               "Chair_2": (0.0, 3.7), "Bench": (1.2, 3.0), "Sofa": (2.0, 5.0), "Door": (2.0, 0.0)}
    labels = SceneLabels(instances, centres)
    assert labels.seat_at("desk", SEAT_AT) == "office_chair"  # was: the first 'chair' label found (a bench here)
    assert labels.seat_at("dining_table", SEAT_AT) == "dining_chair"
    assert SceneLabels(instances).seat_at("desk", SEAT_AT) == "dining_chair"  # no positions: the first by class
    orders = orders_of("Leo is sitting at the desk. Amy sits at the dining table.", labels, {"Leo": "male"})
    assert first(orders, "Leo") == ("start", "office_chair", "sit")
    assert kinds(orders, "Amy")[-1] == ("sit", "dining_chair")


def test_seated_beside_is_the_librarys():
    assert SEATED_BESIDE == {spec.name for spec in LIBRARY if spec.seated_beside}


@pytest.mark.parametrize("plot, seated", [
    ("Amy is reading on the sofa. Jack walks in from the door, sits next to her and kisses her on the cheek.",
     True),  # lead's QA (8): was a stand before the kiss
    ("Jack and Amy are sitting on the sofa. They hug.", True),
    ("Amy is on the sofa. Jack sits down beside her and puts his arm around her shoulders.", True),  # was: put_down
    ("Amy is on the sofa. Jack stands by the TV. Amy hugs Jack.", False),  # one stands: she gets up
    ("Jack sits on the armchair. Amy sits on the sofa. Jack kisses her.", False),  # two seats: he gets up
])
def test_two_sitting_side_by_side_touch_in_their_seats(nlp, scenes, plot, seated):
    orders = orders_of(plot, scenes["living_room"])
    stands = [name for name, rows in orders.characters.items() if any(o.kind == "stand" for o in rows)]
    assert (stands == []) == seated
    assert all(o.kind == "interact" for o in (orders.characters["Amy"][-1], orders.characters["Jack"][-1]))


@pytest.mark.parametrize("plot", ["Lena is lying on the bed. Tom knocks, enters and sits on the chair. Lena sits up.",
                                  "Lena is asleep in bed. She wakes up and sits up."])
def test_who_sits_up_in_bed_sits_on_it_where_she_lies(nlp, scenes, plot):
    orders = orders_of(plot, scenes["bedroom"])  # was: stand, walk to the bed, sit on it
    assert kinds(orders, "Lena") == [("start", "bed"), ("sit", "bed")]
    orders = orders_of("Lena is lying on the bed. She sits on the chair.", scenes["bedroom"])
    assert kinds(orders, "Lena") == [("start", "bed"), ("stand", "bed"), ("walk", "chair"), ("sit", "chair")]


@pytest.mark.parametrize("plot, gone, waiter", [("Once Tarik has gone, Runa lies down on the sofa.", "Tarik", "Runa"),
                                                ("When Lola is gone, Marta sits down.", "Lola", "Marta")])
def test_who_has_gone_has_left(nlp, scenes, plot, gone, waiter):
    cast = {"Tarik": "male", "Runa": "female", "Lola": "female", "Marta": "female"}
    orders = orders_of(plot, scenes["living_room"], cast)  # was: the one gone idled, nobody waited
    assert kinds(orders, gone) == [("leave", "door")]
    assert (gone, 0) in orders.characters[waiter][0].after
    assert kinds(orders_of("Tarik has gone to the window.", scenes["living_room"], cast), "Tarik") == [("walk", "window")]


def test_already_there_is_there_from_the_start(nlp, scenes):
    orders = orders_of("Sami kisses his wife goodnight. Edie is already in bed.", scenes["bedroom"],
                       {"Sami": "male", "Edie": "female"})  # was: she walked to the bed after the kiss
    assert first(orders, "Edie") == ("start", "bed", "lie")
    assert interactions(orders, "Sami") == [("kiss", "Edie", "actor")]


@pytest.mark.parametrize("plot", ["Rafe, the waiter, sets a cup of tea down in front of Tamsin.",
                                  "Rafe places a plate before Tamsin."])
def test_setting_something_down_for_someone_serves_them(nlp, scenes, plot):
    orders = orders_of(plot, scenes["cafe"], {"Rafe": "male", "Tamsin": "female"})  # was: a put_down alone
    assert interactions(orders, "Rafe") == [("hand_over", "Tamsin", "actor")]


def test_a_past_tense_verb_the_tagger_reads_as_an_adjective(nlp, scenes):
    orders = orders_of("Nina burst in. Casimir tickled Bartolo.", scenes["bedroom"],
                       {"Casimir": "male", "Bartolo": "male", "Nina": "female"})  # was: both idled
    assert interactions(orders, "Casimir") == [("tickle", "Bartolo", "actor")]


def test_doubled_consonant_forms_are_verbs(nlp, scenes):
    orders = orders_of("Lena is stretching and clapping.", scenes["living_room"], {"Lena": "female"})
    assert [o.action for o in orders.characters["Lena"]] == ["stretch", "clap"]  # was: the clap lost


def test_seated_actions_are_motions_seated_acts():
    from pipeline.motion.act import ACTIONS
    assert SEATED_ACTIONS == {name for name, spec in ACTIONS.items() if spec.seated}


def test_who_sits_up_and_stretches_stretches_seated(nlp, scenes):
    orders = orders_of("Lena is asleep in bed. She wakes up, sits up and stretches.", scenes["bedroom"])
    assert kinds(orders, "Lena") == [("start", "bed"), ("sit", "bed"), ("act", None)]  # was: a stand first


@pytest.mark.parametrize("plot", ["Tom is lying in bed, reading.", "Lying on the bed, Tom reads a book."])
def test_who_reads_lying_in_bed_sits_up_for_it(nlp, scenes, plot):
    orders = orders_of(plot, scenes["bedroom"])  # was: an act while lying, which motion cannot play
    assert kinds(orders, "Tom") == [("start", "bed"), ("sit", "bed"), ("act", None)]
    assert orders.characters["Tom"][0].pose == "lie"
