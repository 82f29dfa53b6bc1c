"""Room words are places (issue 13): 'goes into the bedroom' walks into the bedroom, 'is in the kitchen'
starts there, 'comes into the bedroom' is an entrance that goes there. Before rooms were places a room word
grounded to nothing: the lead's 'Maya comes home through the front door, says hello to him and goes into the
bedroom' walked to a random point.

The labels and places are those the scene module gives the lead's hand-made apartment (/tmp/lead9/apt.glb,
session 9: a living room with an open kitchen and a dining table, the front door in it, and a bedroom with a
desk behind a partition opening): ``pipeline.scene.rooms`` names its two rooms' places living room, kitchen,
dining room | bedroom, study.
"""
import pytest

from pipeline.plot.labels import SceneLabels
from pipeline.plot.module import ground, make_orders, orders_for_scene, orders_json
from pipeline.seeding import seeded_rng

APARTMENT = SceneLabels(
    {"sofa": ["Sofa_Corner"], "table_coffee": ["Table_Coffee"], "tv_cabinet": ["TV_Cabinet"],
     "armchair_wing": ["Armchair_Wing"], "dining_table": ["DiningTable"], "chair": ["Chair_Oak_001", "Chair_Oak_002",
                                                                                  "Chair_Design"],
     "island_kitchen": ["Island_Kitchen"], "oven": ["Oven_Double"], "stool_bar": ["Stool_Bar_001", "Stool_Bar_002"],
     "bed": ["Bed_King"], "desk": ["Desk"], "wardrobe": ["Wardrobe"], "door_entrance": ["Door_Entrance"],
     "floor": ["Floor"]},
    {"Sofa_Corner": (1.35, 5.0), "DiningTable": (3.6, 1.7), "Chair_Oak_001": (3.6, 0.45), "Chair_Oak_002": (3.6, 2.95),
     "Chair_Design": (6.9, 4.6), "Desk": (6.9, 5.68), "Bed_King": (7.8, 2.5), "Door_Entrance": (4.65, -0.06),
     "Armchair_Wing": (3.0, 3.9), "Island_Kitchen": (4.2, 4.15), "Oven_Double": (5.1, 5.68),
     "Stool_Bar_001": (3.9, 3.55), "Stool_Bar_002": (4.5, 3.11), "Wardrobe": (6.06, 2.2)},
    {"living_room": ("Rooms/Living_Room",), "kitchen": ("Rooms/Kitchen",), "dining_room": ("Rooms/Dining_Room",),
     "bedroom": ("Rooms/Bedroom",), "study": ("Rooms/Study",)},
    rooms=2,
    anchors={"Rooms/Living_Room": ("Sofa_Corner",), "Rooms/Kitchen": ("Island_Kitchen", "Oven_Double"),
             "Rooms/Dining_Room": ("DiningTable",), "Rooms/Bedroom": ("Bed_King", "Wardrobe"), "Rooms/Study": ("Desk",)})
CAST = {"Maya": "female", "Tom": "male"}


def _orders(plot: str, labels: SceneLabels = APARTMENT) -> dict:
    orders = make_orders(plot, {n: g for n, g in CAST.items() if n in plot}, "offline", None, labels,
                         seeded_rng(0, "orders", "plot"), "none")
    return orders_json(orders, ground(orders, labels, lambda name, index: seeded_rng(0, "orders", name, index)))


def _steps(document: dict, name: str) -> list[tuple]:
    return [(row["kind"], row["target"], row["target_path"]) for row in document["characters"][name]]


def test_the_leads_apartment_plot_goes_into_the_bedroom():
    document = _orders("Tom watches TV on the corner sofa. Maya comes home through the front door, says hello to "
                       "him and goes into the bedroom.")
    rows = document["characters"]["Maya"]
    assert (rows[0]["kind"], rows[0]["target"], rows[0]["action"]) == ("start", "door_entrance", "enter")
    assert _steps(document, "Maya")[-1] == ("walk", "bedroom", "/Shot/Scene/Rooms/Bedroom")


@pytest.mark.parametrize("plot, steps", [
    ("Maya walks into the kitchen. Then she heads for the living room.",
     [("walk", "kitchen", "/Shot/Scene/Rooms/Kitchen"), ("walk", "living_room", "/Shot/Scene/Rooms/Living_Room")]),
    ("Maya goes to the lounge and sits on the sofa.",
     [("walk", "living_room", "/Shot/Scene/Rooms/Living_Room"), ("walk", "sofa", "/Shot/Scene/Sofa_Corner"),
      ("sit", "sofa", "/Shot/Scene/Sofa_Corner")]),
    ("Maya is in the bedroom.", [("start", "bedroom", "/Shot/Scene/Rooms/Bedroom")]),
    ("Maya walks to the study.", [("walk", "study", "/Shot/Scene/Rooms/Study")]),
])
def test_a_room_word_is_a_place_walked_to_or_started_in(plot, steps):
    assert _steps(_orders(plot), "Maya") == steps


def test_coming_into_a_room_is_an_entrance_that_goes_there():
    document = _orders("Tom comes into the bedroom and lies down on the bed.")
    rows = document["characters"]["Tom"]
    assert (rows[0]["kind"], rows[0]["target"], rows[0]["action"]) == ("start", "door_entrance", "enter")
    assert _steps(document, "Tom")[1] == ("walk", "bedroom", "/Shot/Scene/Rooms/Bedroom")
    assert _steps(document, "Tom")[-1][:2] == ("lie", "bed")


@pytest.mark.parametrize("plot, kind, label, instances", [
    ("Maya is sitting in the living room.", "start", "sofa", {"Sofa_Corner"}),
    ("Maya is sitting in the kitchen.", "start", "stool_bar", {"Stool_Bar_001", "Stool_Bar_002"}),
    ("Maya is asleep in the bedroom.", "start", "bed", {"Bed_King"}),
    ("Maya sits down in the dining room.", "sit", "chair", {"Chair_Oak_001", "Chair_Oak_002"}),
])
def test_sitting_or_lying_in_a_room_takes_a_seat_of_that_room(plot, kind, label, instances):
    """Before, 'the kitchen is no seat: sitting on the chair at it' took the first chair label, any instance
    (the bedroom's desk chair as well as a dining chair)."""
    found = _steps(_orders(plot), "Maya")[-1]
    assert found[:2] == (kind, label) and found[2].rpartition("/")[2] in instances, found


def test_leaving_the_room_stays_an_exit():
    assert _steps(_orders("Maya leaves the room."), "Maya")[-1] == ("leave", "door_entrance",
                                                                    "/Shot/Scene/Door_Entrance")


def test_a_room_the_scene_lacks_is_said_in_one_line():
    document = _orders("Maya goes into the bathroom. Then she walks into the bathroom again.")
    lines = [repair["message"] for repair in document["repairs"] if repair["rule"] == "no-room"]
    assert len(lines) == 1 and lines[0].startswith("no bathroom in this scene"), document["repairs"]
    assert all(row["target"] != "bathroom" for row in document["characters"]["Maya"])


def test_on_a_one_room_preset_a_room_word_keeps_its_reading_and_a_missing_room_is_said():
    """The living-room preset is one room: 'walks into the living room' stays the entrance it was; 'goes into
    the kitchen' names a room it does not have, said in a repair line (before: nothing said)."""
    entrance = orders_for_scene("living_room", "Amy walks into the living room and sits on the sofa.",
                                {"Amy": "female"})
    rows = entrance["characters"]["Amy"]
    assert (rows[0]["kind"], rows[0]["action"]) == ("start", "enter") and rows[-1]["kind"] == "sit"
    assert not [r for r in entrance["repairs"] if r["rule"] == "no-room"]
    kitchen = orders_for_scene("living_room", "Amy goes into the kitchen.", {"Amy": "female"})
    assert [r["message"][:32] for r in kitchen["repairs"] if r["rule"] == "no-room"] == [
        "no kitchen in this scene (its ro"]
    assert all(row["target"] != "kitchen" for row in kitchen["characters"]["Amy"])
