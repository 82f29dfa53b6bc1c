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
    # the next action of a series after a name is no aside (session 12: the hug was dropped)
    ("Nora walks over to Tom, hugs him, and leaves.", "Nora walks over to Tom, hugs him, and leaves."),
    ("Nora goes over to Tom, nods, and leaves.", "Nora goes over to Tom, nods, and leaves."),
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
    orders = orders_of("Nora walks over to Tom, hugs him, and leaves.", living)  # was: no hug (session 12)
    assert interactions(orders, "Nora") == [("hug", "Tom", "actor")]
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


@pytest.mark.parametrize("plot, action", [("Tom runs over and hugs Lena.", "hug"),
                                          ("Tom comes over and hugs Lena.", "hug"),
                                          ("Tom hurries over and kisses Lena.", "kiss"),
                                          ("Tom walks in and hugs Lena.", "hug")])
def test_a_walk_then_an_interaction_keeps_the_walker_the_actor(nlp, scenes, plot, action):
    orders = orders_of(plot, scenes["living_room"], {"Lena": "female"})  # was: Lena acted (or nobody)
    assert interactions(orders, "Tom") == [(action, "Lena", "actor")]
    if "over" in plot:
        assert [(o.kind, o.partner) for o in orders.characters["Tom"]][0] == ("walk", "Lena")


@pytest.mark.parametrize("plot, name, start", [
    ("Grandpa is asleep in the armchair. Tom walks in and hugs him.", "Grandpa", ("armchair", "sit")),
    ("Tom walks in. Mom hugs him.", "Mom", None),  # was: 'Mom' is nobody the plot names
    ("Grandma Rose sits on the sofa. Tom hugs her.", "Rose", None),  # the title names Rose
    ("Mr. Frank walks in and waves at Amy.", "Frank", ("door", "stand")),
])
def test_family_words_and_titles_name_people(nlp, scenes, plot, name, start):
    orders = orders_of(plot, scenes["living_room"])
    assert name in orders.characters and any(o.kind == "interact" for o in orders.characters[name])
    first = orders.characters[name][0]
    if start:
        assert (first.kind, first.target, first.pose) == ("start", *start)
    assert orders.genders[name] == ("female" if name in ("Mom", "Rose") else "male")


def test_the_moment_is_as_soon_as(nlp, scenes):
    cast = {"Teodor": "male", "Joaquim": "male"}
    orders = orders_of("The moment Teodor sits down on the couch, Joaquim cheers.", scenes["living_room"], cast)
    assert kinds(orders, "Teodor") == [("walk", "sofa"), ("sit", "sofa")]  # was: an OrderError (a place 'Joaquim cheers')
    assert [(o.action, o.after) for o in orders.characters["Joaquim"]] == [("cheer", (("Teodor", 1),))]


def test_storming_off_out_of_the_room_leaves_and_walking_away_to_the_door_does_not(nlp, scenes):
    orders = orders_of("Amy storms off out of the room.", scenes["living_room"])
    assert kinds(orders, "Amy")[-1] == ("leave", "door")
    orders = orders_of("Jack punches Amy in the stomach and walks away to the door.", scenes["living_room"])
    assert kinds(orders, "Jack")[-1] == ("walk", "door")


@pytest.mark.parametrize("scene, plot, name, start", [
    ("living_room", "Mia, on the sofa, hands Ben a cup.", "Mia", ("sofa", "sit")),
    ("living_room", "Amy, by the bookshelf, shrugs.", "Amy", ("bookshelf", "stand")),
    ("bedroom", "Lena, in bed, reads a book.", "Lena", ("bed", "lie")),
])
def test_a_place_aside_after_the_name_is_where_they_start(nlp, scenes, scene, plot, name, start):
    orders = orders_of(plot, scenes[scene])
    first = orders.characters[name][0]
    assert (first.kind, first.target, first.pose) == ("start", *start)
    assert all(o.kind != "walk" for o in orders.characters[name])  # reads where she lies: no walk to the bed


def test_who_follows_her_in_enters_and_goes_on_to_his_seat(nlp, scenes):
    orders = orders_of("Mia comes in and sits on the sofa. Ben follows her in and sits on a chair.", scenes["cafe"])
    assert kinds(orders, "Ben") == [("start", "door"), ("walk", "chair"), ("sit", "chair")]  # was: no entrance
    assert orders.characters["Ben"][0].action == "enter" and not orders.characters["Ben"][1].after


def test_a_tiptoe_goes_on_to_each_place(nlp, scenes):
    orders = orders_of("Tom tiptoes over to the wardrobe, then to the window.", scenes["bedroom"])
    assert [(o.action, o.target) for o in orders.characters["Tom"]] == [("tiptoe", "wardrobe"), ("tiptoe", "window")]


def test_one_who_walks_in_keeps_the_walk_in_when_someone_else_acts_on_them(nlp, scenes):
    orders = orders_of("When Lisa walks in, Tom waves at her.", scenes["living_room"], {"Lisa": "female"})
    assert kinds(orders, "Lisa")[:2] == [("start", "door"), ("walk", None)]  # was: the wave took her walk's place
    assert orders.characters["Tom"][0].after == (("Lisa", 1),)  # and Tom's wave did not wait for her
    orders = orders_of("Lisa walks in and hugs Tom.", scenes["living_room"], {"Lisa": "female"})
    assert kinds(orders, "Lisa") == [("start", "door"), ("interact", None)]  # her own walk in goes to him


@pytest.mark.parametrize("plot", ["Jack stands by the window the whole time. Amy walks to the couch.",
                                  "Jack waits at the window.", "At the start, Jack is by the window."])
def test_a_place_the_scene_lacks_is_an_error_for_standing_and_waiting_too(nlp, scenes, plot):
    from pipeline.errors import OrderError
    from pipeline.plot.labels import SceneLabels
    from pipeline.plot.parser import parse_plot

    labels = SceneLabels({k: v for k, v in scenes["living_room"].instances.items() if k != "window"})
    with pytest.raises(OrderError, match="no 'window' in the scene"):  # was: Jack idled, no error
        parse_plot(plot, {}, labels)
    assert kinds(orders_of("Amy is on the phone. Jack waits in silence.", labels), "Jack") == [("stay", None)]


def test_the_first_verbs_object_is_not_the_next_verbs_subject(nlp, scenes):
    orders = orders_of("Amy shakes hands with Jack, then tickles him.", scenes["living_room"])  # was: Jack tickled
    assert interactions(orders, "Amy") == [("handshake", "Jack", "mutual"), ("tickle", "Jack", "actor")]
    orders = orders_of("Amy talks with Jack, then leaves.", scenes["living_room"])
    assert kinds(orders, "Amy")[-1] == ("leave", "door")


def test_found_by_the_second_batch_of_probes(nlp, scenes):
    living, cast = scenes["living_room"], {"Wanda": "female", "Piet": "male", "Nell": "female", "Abe": "male"}
    orders = orders_of("Piet sneaks up on Wanda and tickles her ribs.", living, cast)  # was: an unknown act
    assert interactions(orders, "Piet") == [("tickle", "Wanda", "actor")]
    orders = orders_of("Nell is helped to her feet by Abe.", living, cast)  # was: both idle
    assert interactions(orders, "Abe") == [("help_up", "Nell", "actor")]
    orders = orders_of("Wanda points at the window. Piet walks over to it.", living, cast)  # "it": the window
    assert kinds(orders, "Piet") == [("walk", "window")]
    orders = orders_of("Omar walks over to the window and then back to the counter.", scenes["cafe"])
    assert kinds(orders, "Omar") == [("walk", "window"), ("walk", "counter")]  # the counter was lost
    orders = orders_of("BRAM, at his desk, types on his laptop.", scenes["bedroom"], {"Bram": "male"})
    assert (orders.characters["Bram"][0].target, orders.characters["Bram"][0].pose) == ("chair", "sit")


def test_they_are_the_others_and_three_listed_names_all_act(nlp, scenes):
    living = scenes["living_room"]
    orders = orders_of("Jack and Amy sit on the sofa. Tom walks in and they both wave at him.", living)
    # was: an OrderError (three in one interaction: "they" took in Tom)
    assert interactions(orders, "Tom") == [("wave", "Jack", "receiver"), ("wave", "Amy", "receiver")]
    orders = orders_of("Amy, Jack and Tom stand by the window. They all wave.", living)  # was: an OrderError
    for name in ("Amy", "Jack", "Tom"):  # and Amy was dropped from the list
        assert [(o.kind, o.target or o.action) for o in orders.characters[name]] == [("start", "window"),
                                                                                   ("act", "wave")]
    orders = orders_of("Amy, Jack, and Tom sit on the sofa.", living)
    assert all(kinds(orders, name)[-1] == ("sit", "sofa") for name in ("Amy", "Jack", "Tom"))


@pytest.mark.parametrize("plot, second", [
    ("Ngozi sits on the armchair and Bartholomew on the sofa.", [("walk", "sofa"), ("sit", "sofa")]),
    ("Ngozi walks to the window and Bartholomew to the bookshelf.", [("walk", "bookshelf")]),
    ("Ngozi is on the sofa and Bartholomew in the armchair.", [("start", "armchair")]),
])
def test_a_gapped_verb_is_the_second_persons_too(nlp, scenes, plot, second):
    orders = orders_of(plot, scenes["living_room"], {"Ngozi": "female", "Bartholomew": "male"})
    assert kinds(orders, "Bartholomew") == second  # was: Bartholomew idled


def test_a_list_of_companions_is_no_gap(nlp, scenes):
    from pipeline.plot.clauses import fill_gaps

    names = {"Ngozi", "Tom", "Jack"}
    assert fill_gaps("Ngozi walks in with Tom and Jack to the sofa.", names) == \
        "Ngozi walks in with Tom and Jack to the sofa."
    assert fill_gaps("Ngozi sits next to Tom and Jack on the sofa.", names) == \
        "Ngozi sits next to Tom and Jack on the sofa."
    assert fill_gaps("Ngozi sits on the sofa and Tom on the bed.", names) == \
        "Ngozi sits on the sofa and Tom sits on the bed."


def test_a_body_part_is_no_missing_furniture(nlp, scenes):
    orders = orders_of("Ngozi sits on the edge of the sofa. Bartholomew lies down with his head in her lap.",
                       scenes["living_room"], {"Ngozi": "female", "Bartholomew": "male"})  # was: no 'lap' in the scene
    assert kinds(orders, "Bartholomew")[-1] == ("lie", "sofa")


def test_a_trailing_as_soon_as_or_when_clause_happens_first(nlp, scenes):
    living = scenes["living_room"]
    orders = orders_of("Jack sits on the sofa. He stands up as soon as Amy enters.", living)
    assert orders.characters["Jack"][-1].after == (("Amy", 1),)  # was: no wait for her
    orders = orders_of("Jack waves at Amy when she sits down on the armchair.", living)
    # was: her side of the wave came before her walk and sit, and Jack's wave waited for her sit (a deadlock)
    assert kinds(orders, "Amy") == [("walk", "armchair"), ("sit", "armchair"), ("interact", None)]
    assert orders.characters["Jack"][0].after == (("Amy", 1),)
    orders = orders_of("Jack is reading on the sofa when Amy comes in.", living)  # a background stays one
    assert not any(o.after for o in orders.characters["Jack"])


def test_two_peoples_clauses_joined_by_and_are_told_in_turn(nlp, scenes):
    living = scenes["living_room"]
    orders = orders_of("Greta points at the door, and Felipe leaves.", living, {"Greta": "female", "Felipe": "male"})
    assert orders.characters["Felipe"][0].after == (("Greta", 0),)  # was: he left as she pointed
    orders = orders_of("Amy bows, and Jack applauds.", living)
    assert orders.characters["Jack"][0].after == (("Amy", 0),)
    orders = orders_of("Amy sits on the sofa, then she waves.", living)  # one person: her own order already
    assert not any(o.after for o in orders.characters["Amy"])
