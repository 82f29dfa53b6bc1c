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
