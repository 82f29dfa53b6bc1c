"""Parser rules of session 9 (issue 13), found by the fresh probes of tests/plot/dev_probes_s9: entrances and
exits in more wordings ("lets herself in", "makes his exit", "disappears through the door", "follows her out",
"slips out of bed"), postures kept ("remains seated in the armchair", "stays lying on the bed"), whole-shot day
parts ("all morning"), "lain", things done to oneself or outbursts the library lacks ("gets dressed", "bursts
into tears": named, never dropped), and a place one does something "from" as the scene opens even when the act
waits for another. Each was wrong before."""

import pytest

from test_rules_s4 import interactions, orders_of
from test_rules_s7 import kinds

CAST = {"Radu": "male", "Magda": "female", "Ksenia": "female", "Parisa": "female", "Yusuf": "male",
        "Leyla": "female", "Anjali": "female", "Sunil": "male", "Bogdan": "male", "Irina": "female"}


def unknown_texts(orders, name):
    return [o.text for o in orders.characters[name] if o.kind == "act" and o.action is None]


@pytest.mark.parametrize("plot", ["Ksenia lets herself in and flops onto the sofa.",  # was: no entrance
                                  "Ksenia makes a grand entrance and flops onto the sofa."])  # was: a walk to the door
def test_more_entrance_wordings_start_at_the_door(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"], CAST)
    assert kinds(orders, "Ksenia")[0] == ("start", "door")


@pytest.mark.parametrize("plot", ["Radu makes his exit through the back door.",  # was: an entrance
                                  "Radu disappears through the door.",  # was: an unknown action
                                  "Radu vanishes."])
def test_more_exit_wordings_leave(nlp, scenes, plot):
    orders = orders_of(plot, scenes["bedroom"], CAST)
    assert [k for k, _ in kinds(orders, "Radu")][-1:] == ["leave"]


def test_who_follows_someone_out_leaves_after_her(nlp, scenes):
    orders = orders_of("Magda stands by the door. Radu follows her out.", scenes["bedroom"], CAST)
    assert kinds(orders, "Magda")[-1] == ("leave", "door")  # was: Radu walked to her, nobody left
    assert orders.characters["Radu"][-1].kind == "leave"
    assert orders.characters["Radu"][-1].after == (("Magda", len(orders.characters["Magda"]) - 1),)


def test_slipping_out_of_bed_starts_in_it(nlp, scenes):
    orders = orders_of("Radu slips out of bed, gets dressed and disappears through the door.", scenes["bedroom"], CAST)
    rows = orders.characters["Radu"]
    assert (rows[0].kind, rows[0].target, rows[0].pose) == ("start", "bed", "lie")  # was: only a leave
    assert unknown_texts(orders, "Radu") == ["gets dressed"]  # was: dropped
    assert rows[-1].kind == "leave"


@pytest.mark.parametrize("plot, start", [
    ("Throughout the scene, Parisa remains seated in the armchair.", ("start", "armchair", "sit")),  # was: a walk
    ("Parisa remains seated at the desk.", ("start", "chair", "sit")),
    ("Parisa stays lying on the bed the whole time.", ("start", "bed", "lie")),
])
def test_a_posture_kept_is_the_opening_held(nlp, scenes, plot, start):
    scene = "bedroom" if "bed" in plot or "desk" in plot else "living_room"
    rows = orders_of(plot, scenes[scene], CAST).characters["Parisa"]
    assert (rows[0].kind, rows[0].target, rows[0].pose) == start
    assert [(o.kind, o.hold) for o in rows[1:]] == [("stay", True)]


def test_a_day_part_is_the_whole_shot(nlp, scenes):
    rows = orders_of("Radu stays in bed all morning, reading.", scenes["bedroom"], CAST).characters["Radu"]
    assert any(o.kind == "stay" and o.hold for o in rows)  # was: a stay that ended


def test_lain_is_lying(nlp, scenes):
    orders = orders_of("No sooner had Bogdan lain down on the bed than his daughter Irina ran in and tickled him.",
                       scenes["bedroom"], CAST)
    assert ("lie", "bed") in kinds(orders, "Bogdan")  # was: seated, and 'lain down' an unknown action


def test_an_outburst_is_named_not_an_entrance(nlp, scenes):
    orders = orders_of("Sunil proposes to Anjali at the table, and she bursts into tears.", scenes["cafe"], CAST)
    assert unknown_texts(orders, "Anjali") == ["bursts into tears"]  # was: dropped


def test_from_a_seat_as_a_first_move_even_when_the_act_waits(nlp, scenes):
    orders = orders_of("The moment Yusuf walks through the door, Leyla waves at him from the sofa.",
                       scenes["cafe"], CAST)
    rows = orders.characters["Leyla"]
    assert (rows[0].kind, rows[0].target, rows[0].pose) == ("start", "sofa", "sit")  # was: walked there after him
    assert rows[1].kind == "interact" and rows[1].after  # the wave still waits for him


def test_screenplay_dialogue_is_speech_not_action(nlp, scenes):
    plot = ("INT. BEDROOM - NIGHT\nLUCJAN sits at the desk, typing. MAGDA stands in the doorway.\nMAGDA\n(softly)\n"
            "Come to bed.\nHe sighs and follows her out.")
    orders = orders_of(plot, scenes["bedroom"], {"Lucjan": "male", "Magda": "female"})
    assert kinds(orders, "Magda") == [("start", "door"), ("leave", "door")]  # was: a walk to the bed she named


def test_a_parenthetical_under_a_cue_places_the_speaker(nlp, scenes):
    plot = ("INT. LIVING ROOM - EVENING\n\nAKOSUA is at the window, looking out.\n\nKWAME\n(from the doorway)\n"
            "You're still here?\n\nAkosua turns and shrugs.")
    orders = orders_of(plot, scenes["living_room"], {"Akosua": "female", "Kwame": "male"})
    assert kinds(orders, "Kwame")[0] == ("start", "door")  # was: idle anywhere
    assert [o.action for o in orders.characters["Akosua"] if o.kind == "act"] == ["look_window", "shrug"]


@pytest.mark.parametrize("plot, sitter, riser", [
    ("Oona sits down on the couch. Rauno gets up and hugs her.", "Oona", "Rauno"),
    ("Ines sat down on the settee. Leo got up from the armchair and hugged her.", "Ines", "Leo"),
])
def test_one_who_gets_up_to_answer_the_sentence_before_waits_for_it(nlp, scenes, plot, sitter, riser):
    orders = orders_of(plot, scenes["living_room"], {"Oona": "female", "Rauno": "male", "Ines": "female", "Leo": "male"})
    sit = next(i for i, o in enumerate(orders.characters[sitter]) if o.kind == "sit")
    stand = next(o for o in orders.characters[riser] if o.kind == "stand")
    assert stand.after == ((sitter, sit),)  # was: he got up while she was still on her way


def test_sentences_of_different_people_that_do_not_answer_stay_parallel(nlp, scenes):
    orders = orders_of("Oona sits down on the couch. Rauno gets up and walks to the window.", scenes["living_room"],
                       {"Oona": "female", "Rauno": "male"})
    assert not any(o.after for o in orders.characters["Rauno"])


@pytest.mark.parametrize("plot, hitter, struck", [
    ("Arjun kicks Rohan. Meera rushes over and slaps him.", "Arjun", "Rohan"),
    ("Kwame punches Lutz. Ines pulls him away and slaps him.", "Kwame", "Lutz"),
])
def test_a_third_persons_blow_after_a_blow_goes_to_the_one_who_struck(nlp, scenes, plot, hitter, struck):
    cast = {"Arjun": "male", "Rohan": "male", "Meera": "female", "Kwame": "male", "Lutz": "male", "Ines": "female"}
    orders = orders_of(plot, scenes["living_room"], cast)
    third = "Meera" if "Meera" in plot else "Ines"
    assert interactions(orders, third)[-1] == ("slap", hitter, "actor")  # was: the latest man, the one struck


def test_a_third_persons_help_after_a_blow_goes_to_the_one_struck(nlp, scenes):
    orders = orders_of("Dev kicks Kabir. Sana runs over and helps him up.", scenes["living_room"],
                       {"Dev": "male", "Kabir": "male", "Sana": "female"})
    assert interactions(orders, "Sana") == [("help_up", "Kabir", "actor")]


def test_a_pronoun_is_not_the_one_the_next_clause_names(nlp, scenes):
    orders = orders_of("Freya hugs Maren goodbye. She leaves, and Maren sits down at the desk.", scenes["bedroom"],
                       {"Freya": "female", "Maren": "female"})
    assert interactions(orders, "Freya") == [("hug", "Maren", "actor")]  # was: no hug ("goodbye" hid Maren)
    assert kinds(orders, "Freya")[-1] == ("leave", "door")  # was: Maren left, and her sit was lost
    maren = orders.characters["Maren"]
    assert [(o.kind, o.target) for o in maren][-2:] == [("walk", "chair"), ("sit", "chair")]
    assert maren[-2].after == (("Freya", len(orders.characters["Freya"]) - 1),)


@pytest.mark.parametrize("plot, after", [
    ("Sara flops onto the sofa. Then she walks to the window.", [("stand", "sofa"), ("walk", "window")]),
    ("Sara flops onto the sofa. Then she gets up and walks to the window.", [("stand", "sofa"), ("walk", "window")]),
])
def test_one_who_collapsed_onto_a_seat_is_seated_there(nlp, scenes, plot, after):
    # motion's collapse is a heavy sit: main built no stand after it, and the walk from the seat failed
    # ("the path start is 0.42 m from walkable floor"); "gets up" put an opening sit before the collapse
    rows = kinds(orders_of(plot, scenes["living_room"], {"Sara": "female"}), "Sara")
    assert rows[rows.index(("act", "sofa")) + 1:] == after


def test_check_valid_knows_a_collapse_seats(scenes):
    from pipeline.plot.orders import Order, OrderSet
    from pipeline.plot.validate import check_valid

    seated = OrderSet({"Sara": [Order("act", "sofa", action="collapse"), Order("walk", "window")]})
    assert any("walk while sitting" in problem for problem in check_valid(seated, scenes["living_room"]))
    stood = OrderSet({"Sara": [Order("act", "sofa", action="collapse"), Order("stand", "sofa"), Order("walk", "window")]})
    assert check_valid(stood, scenes["living_room"]) == []


def test_a_bag_dropped_onto_the_sofa_is_no_collapse(nlp, scenes):
    orders = orders_of("Bongani gets home from work, drops his bag and flops onto the sofa.", scenes["living_room"],
                       {"Bongani": "male"})
    assert [o.action for o in orders.characters["Bongani"] if o.kind == "act"] == ["put_down", "collapse"]  # was: two


def test_a_name_the_tagger_reads_as_a_verb_is_still_the_name(nlp, scenes):
    orders = orders_of("Anders teases Tove. She slaps him.", scenes["living_room"], {"Tove": "female", "Anders": "male"})
    # was: 'Tove' an unknown action of Anders's, so 'she' (no woman named yet) was Anders and slapped Tove
    assert interactions(orders, "Tove") == [("slap", "Anders", "actor")]
    assert interactions(orders, "Anders") == [("slap", "Tove", "receiver")]


def test_a_name_after_a_person_noun_and_a_comma_is_that_person(nlp, scenes):
    orders = orders_of("Hyun-woo leans on the bar and chats with the barista, Min-ji.", scenes["cafe"],
                       {"Hyun-woo": "male", "Min-ji": "female"})  # was: OrderError, 'the barista' is nobody
    assert interactions(orders, "Hyun-woo") == [("talk", "Min-ji", "mutual")]


@pytest.mark.parametrize("plot, name", [
    ("Elif hugs Ayse, who is sitting in the armchair.", "Ayse"),  # the parse made 'hugs' a modifier of Ayse
    ("Elif hugs their mother Ayşe, who is sitting in the armchair.", "Ayşe"),  # the clause hangs on the apposition
    ("Elif walks in and hugs Ayse, who is sitting in the armchair.", "Ayse"),  # was: Ayse hugged Elif
    ("Elif packs her bag, hugs Ayse, who is sitting in the armchair, and walks out.", "Ayse"),  # was: Ayse walked out
])
def test_one_who_is_sitting_in_a_relative_clause_on_the_object_sits_there_from_the_start(nlp, scenes, plot, name):
    orders = orders_of(plot, scenes["living_room"], {"Elif": "female", name: "female"})
    sitter = orders.characters[name]
    assert (sitter[0].kind, sitter[0].target, sitter[0].pose) == ("start", "armchair", "sit")  # was: a walk there after
    assert interactions(orders, "Elif") == [("hug", name, "actor")]
    assert ("leave" in [o.kind for o in orders.characters["Elif"]]) == plot.endswith("walks out.")
    assert "leave" not in [o.kind for o in sitter]


@pytest.mark.parametrize("plot, first, then", [
    ("No sooner had Bogdan lain down on the bed than his daughter Irina ran in and tickled him.", "Bogdan", "Irina"),
    ("No sooner did Bogdan sit down on the bed than Irina walked in.", "Bogdan", "Irina"),
])
def test_no_sooner_than_waits_for_the_first(nlp, scenes, plot, first, then):
    orders = orders_of(plot, scenes["bedroom"], CAST)
    seated = next(i for i, o in enumerate(orders.characters[first]) if o.kind in ("sit", "lie"))
    assert any((first, seated) in o.after for o in orders.characters[then])  # was: no wait


@pytest.mark.parametrize("plot, first, second", [
    ("Sakura lies down on the bed. Kenji switches off the light and lies down next to her.", "Sakura", "Kenji"),
    ("Emma sits on the sofa. Liam comes over and sits next to her.", "Emma", "Liam"),
])
def test_one_who_sits_or_lies_next_to_someone_waits_for_them_to_be_there(nlp, scenes, plot, first, second):
    scene = "bedroom" if "bed" in plot else "living_room"
    orders = orders_of(plot, scenes[scene], {"Sakura": "female", "Kenji": "male", "Emma": "female", "Liam": "male"})
    there = next(i for i, o in enumerate(orders.characters[first]) if o.kind in ("sit", "lie"))
    assert orders.characters[second][0].after == ((first, there),)  # was: both at once, parallel
