"""A window named after its room (``Window_Living``, ``Window_Bedroom``: a hand-made apartment's names) is a
window to the plot: 'stands by the window the whole time' stays there, and 'looks out of the window' looks out of
one (issue 13: the stay was dropped, Tom idled where he stood)."""
from pipeline.plot.labels import SceneLabels
from pipeline.plot.module import ground, make_orders
from pipeline.seeding import seeded_rng

LABELS = SceneLabels(
    {"window_living": ["Window_Living"], "window_bedroom": ["Window_Bedroom"], "sofa": ["Sofa"],
     "door_entrance": ["Door_Entrance"]},
    {"Window_Living": (0.0, 2.0), "Window_Bedroom": (8.0, 2.0), "Sofa": (2.0, 3.0), "Door_Entrance": (4.0, 0.0)})
CAST = {"Tom": "male", "Maya": "female"}


def _orders(plot: str):
    orders = make_orders(plot, CAST, "offline", None, LABELS, seeded_rng(0, "orders", "plot"), "none")
    picks = ground(orders, LABELS, lambda name, index: seeded_rng(0, "orders", name, index))
    return orders, picks


def test_standing_by_a_window_named_for_its_room_the_whole_time_stays_there():
    orders, picks = _orders("Tom stands by the window the whole time. Maya walks in and sits on the sofa.")
    tom = orders.characters["Tom"]
    stays = [order for order in tom if order.kind == "stay"]
    assert stays and stays[-1].hold, tom
    assert tom[0].kind == "start" and tom[0].target in ("window_living", "window_bedroom"), tom
    assert picks["Tom"][0] in ("Window_Living", "Window_Bedroom")


def test_looking_out_of_a_window_named_for_its_room_aims_at_it():
    orders, _ = _orders("Maya looks out of the window.")
    looks = [order for order in orders.characters["Maya"] if order.kind == "act" and order.action == "look_window"]
    assert looks and looks[0].target in ("window_living", "window_bedroom"), orders.characters["Maya"]


def test_a_phrase_finds_the_label_of_its_class_that_shares_its_words():
    labels = SceneLabels({"cabinet_lower": ["Cabinet_Lower"], "island_kitchen": ["Island_Kitchen"],
                          "window_living": ["Window_Living"], "window_bedroom": ["Window_Bedroom"]}, {})
    assert labels.find_class("kitchen island") == "island_kitchen"
    assert labels.find_class("bedroom window") == "window_bedroom"
    assert labels.find_class("counter") == "cabinet_lower"  # no word shared: the first, as before
