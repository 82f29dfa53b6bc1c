"""'Sits at the dining table' sits on a chair at that table, not on any chair of the scene (issue 13/15:
a hand-made apartment's desk chair in the bedroom was drawn for it, the label 'chair' being right)."""
import pytest

from pipeline.plot.labels import SceneLabels
from pipeline.plot.module import ground, make_orders
from pipeline.seeding import seeded_rng

LABELS = SceneLabels(
    {"chair": ["Chair_Desk", "Chair_Table_1", "Chair_Table_2"], "dining_table": ["DiningTable"], "desk": ["Desk"],
     "sofa": ["Sofa"], "door": ["Door"]},
    {"Chair_Desk": (8.0, 5.0), "Chair_Table_1": (3.6, 1.0), "Chair_Table_2": (3.6, 2.4), "DiningTable": (3.6, 1.7),
     "Desk": (8.0, 5.6), "Sofa": (1.0, 5.0), "Door": (4.6, 0.0)})


def _seat_of(plot: str, seed: int) -> str:
    orders = make_orders(plot, {"Maya": "female"}, "offline", None, LABELS, seeded_rng(seed, "orders", "plot"), "none")
    picks = ground(orders, LABELS, lambda name, index: seeded_rng(seed, "orders", name, index))
    sits = [pick for order, pick in zip(orders.characters["Maya"], picks["Maya"]) if order.kind == "sit"]
    assert len(sits) == 1, orders.characters["Maya"]
    return sits[0]


@pytest.mark.parametrize("plot, seats", [
    ("Maya comes in through the door and sits at the dining table.", {"Chair_Table_1", "Chair_Table_2"}),
    ("Maya sits down at the desk.", {"Chair_Desk"}),
])
def test_a_seat_taken_at_a_table_or_desk_is_one_at_it(plot, seats):
    assert {_seat_of(plot, seed) for seed in range(8)} <= seats


def test_two_people_at_two_places_each_sit_at_their_own():
    cast = {"Maya": "female", "Tom": "male"}
    plot = "Maya comes in through the door and sits at the dining table. Tom sits down at the desk."
    for seed in range(4):
        orders = make_orders(plot, cast, "offline", None, LABELS, seeded_rng(seed, "orders", "plot"), "none")
        picks = ground(orders, LABELS, lambda name, index: seeded_rng(seed, "orders", name, index))
        seat = {name: next(p for o, p in zip(orders.characters[name], picks[name]) if o.kind == "sit") for name in cast}
        assert seat["Maya"] in ("Chair_Table_1", "Chair_Table_2") and seat["Tom"] == "Chair_Desk", seat


CAFE = SceneLabels(
    {"chair": ["Chair_01", "Chair_02", "Chair_03", "Chair_04"], "table": ["Table_01", "Table_02"], "door": ["Door"]},
    {"Table_01": (-2.2, -0.2), "Chair_01": (-2.94, -0.07), "Chair_02": (-1.46, -0.07), "Table_02": (1.3, -0.6),
     "Chair_03": (0.56, -0.47), "Chair_04": (2.04, -0.47), "Door": (2.5, -3.4)})


@pytest.mark.parametrize("plot", [
    "Nora is sitting at a table, reading a book. Ben comes in, waves at her and sits down opposite her.",
    "Nora sits at a table. Ben joins her.",
    "Nora and Ben sit at a table.",
    "Nora sits at a table. Ben walks over and sits across from her.",
])
def test_one_who_sits_at_a_table_another_sits_at_takes_the_free_chair_at_it(plot):
    """Ben was given Nora's own chair (each took the chair nearest a table: the first), and walked to it, stood
    behind her and then went round to another (lead's review of main 247f5f9, cafe)."""
    cast = {"Nora": "female", "Ben": "male"}
    tables = {"Chair_01": "Table_01", "Chair_02": "Table_01", "Chair_03": "Table_02", "Chair_04": "Table_02"}
    for seed in range(4):
        orders = make_orders(plot, cast, "offline", None, CAFE, seeded_rng(seed, "orders", "plot"), "none")
        picks = ground(orders, CAFE, lambda name, index: seeded_rng(seed, "orders", name, index))
        seat = {name: next(p for o, p in zip(orders.characters[name], picks[name])
                           if o.kind == "sit" or o.kind == "start" and o.pose == "sit") for name in cast}
        assert seat["Nora"] != seat["Ben"] and tables[seat["Nora"]] == tables[seat["Ben"]], seat


def test_two_on_chairs_anywhere_get_two_chairs():
    cast = {"Nora": "female", "Ben": "male"}
    for seed in range(6):
        orders = make_orders("Nora sits on a chair. Ben sits on a chair.", cast, "offline", None, CAFE,
                             seeded_rng(seed, "orders", "plot"), "none")
        picks = ground(orders, CAFE, lambda name, index: seeded_rng(seed, "orders", name, index))
        seats = [next(p for o, p in zip(orders.characters[n], picks[n]) if o.kind == "sit") for n in cast]
        assert seats[0] != seats[1], seats
