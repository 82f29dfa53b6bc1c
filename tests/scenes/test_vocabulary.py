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
])
def test_labels_from_modelling_tools_reach_their_class(label, expected):
    assert canonical_class(label) == expected


def test_an_unknown_label_keeps_its_own_key():
    assert canonical_class("Hatstand_1") == "hatstand"


def test_a_describing_word_that_is_the_object_stays():
    assert canonical_class("Ceiling_Light") == "ceiling_light"  # a light, not a ceiling
    assert canonical_class("Black") == "black"
