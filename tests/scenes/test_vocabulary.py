"""Labels as other tools write them reach the class that decides how the object is used."""
import pytest

from pipeline.scene.vocabulary import canonical_class


@pytest.mark.parametrize("label, expected", [
    ("Couch", "sofa"), ("settee.002", "sofa"), ("Loveseat_1", "sofa"), ("DayBed", "bed"), ("daybed.001", "bed"),
    ("BunkBed_2", "bed"), ("Ottoman", "stool"), ("pouf.003", "stool"), ("Footstool_1", "stool"),
    ("Window Seat", "bench"), ("bench_2", "bench"), ("BarStool_3", "stool"), ("queen_bed", "bed"),
    # What the object is made of, its colour, size or style after its class.
    ("DiningTable_Oak", "table"), ("Bed_Double", "bed"), ("Sofa_3_Seater", "sofa"), ("Chair_White_02", "chair"),
    ("Coffee_Table_Glass", "coffee_table"), ("Armchair_Leather", "armchair"),
    # Sizes and counts at the end; the class named first, as some tools do.
    ("Sofa_3seat", "sofa"), ("Sofa_3_Seat_Grey", "sofa"), ("Bed_160x200", "bed"), ("Table_4p", "table"),
    ("Chair_Dining_02", "chair"), ("Table_Coffee", "coffee_table"), ("Sofa_Corner_Left", "sofa"),
    ("ChaiseLongue", "sofa"), ("Futon_1", "sofa"), ("BeanBag", "armchair"),
    ("Computer_Desk", "desk"), ("Chair_Design", "chair"), ("Bed_Kids_2", "bed"),
    ("Window_Living", "window"), ("Window_Bedroom_2", "window"), ("Lamp_Floor", "lamp"), ("FloorLamp", "lamp"),
    ("Sink_Kitchen", "sink"), ("Cabinet_Lower", "counter"), ("KitchenCabinet_3", "counter"), ("Base_Unit", "counter"), ("Hob_1", "stove"), ("WC", "toilet"), ("Chest_Of_Drawers", "dresser"),
    ("Armchair_Wing", "armchair"), ("Desk_Hutch", "desk"), ("Bed_Frame", "bed"), ("Sofa_Chesterfield_3", "sofa"), ("WritingDesk.001", "desk"), ("desk", "desk"),
])
def test_labels_from_modelling_tools_reach_their_class(label, expected):
    assert canonical_class(label) == expected


def test_an_unknown_label_keeps_its_own_key():
    assert canonical_class("Hatstand_1") == "hatstand"


def test_another_object_named_after_a_seat_is_not_that_seat():
    # Head-last compounds: a lamp on a table, a cushion of a sofa, a lamp by a bed.
    for label in ("Table_Lamp", "Sofa_Cushion", "Bed_Lamp", "Desk_Lamp_2", "Chair_Leg", "TV_Stand", "TV_Unit",
                  "Bed_Sheet", "Door_Handle", "TV_Remote"):
        assert canonical_class(label) not in ("table", "sofa", "bed", "desk", "chair", "tv", "door"), label


def test_a_describing_word_that_is_the_object_stays():
    assert canonical_class("Ceiling_Light") == "ceiling_light"  # a light, not a ceiling
    assert canonical_class("Black") == "black"
