"""Object classes: the one table that says which scene labels name the same kind of thing.

A label written by a user's modelling tool (``couch``, ``Worktop_2``, ``easy_chair``,
``kitchen_counter``) and a word in a plot (``sofa``, ``counter``, ``telly``) meet here:
both are reduced to a canonical class, so ``sofa`` finds a prim labelled ``couch`` and
``couch`` finds one labelled ``sofa``. The scene side uses the class for affordances
(a ``settee`` is sat on like a ``sofa``); the plot side (``pipeline.plot.labels``) uses
:func:`same_class` when no label is spelled like the phrase.
"""
from __future__ import annotations

import re

#: Canonical class -> other words for it (normalised: lower case, ``_`` between words).
CLASS_WORDS: dict[str, tuple[str, ...]] = {
    "sofa": ("couch", "settee", "loveseat", "love_seat", "divan", "sofa_bed", "corner_sofa",
             "l_shaped_sofa", "sectional", "chesterfield", "chaise_longue", "chaise_lounge", "chaise", "futon",
             "sofabed"),
    "armchair": ("easy_chair", "arm_chair", "recliner", "lounge_chair", "club_chair", "wing_chair", "beanbag",
                 "bean_bag"),
    "chair": ("dining_chair", "side_chair", "kitchen_chair", "desk_chair", "office_chair"),
    "stool": ("bar_stool", "barstool", "counter_stool", "tabouret", "ottoman", "pouf", "pouffe", "footstool",
              "foot_stool", "hassock"),
    "bench": ("settle", "window_seat", "banquette"),
    "bed": ("double_bed", "single_bed", "twin_bed", "mattress", "bunk", "bunk_bed", "bunkbed", "daybed",
            "day_bed"),
    "counter": ("worktop", "kitchen_counter", "countertop", "counter_top", "work_top", "kitchen_unit",
                "kitchen_island", "island", "bar_counter", "kitchen_cabinet", "base_cabinet", "lower_cabinet",
                "base_unit"),
    "tv": ("television", "telly", "tv_set", "television_set", "tele", "flat_screen", "flatscreen",
           "led_tv", "tv_screen"),
    "table": ("dining_table", "kitchen_table"),
    "desk": ("writing_desk", "computer_desk", "office_desk", "workstation", "bureau"),
    "coffee_table": ("cocktail_table", "low_table"),
    "door": ("front_door", "doorway", "entrance", "entry_door", "door_leaf"),
    "plant": ("houseplant", "potted_plant", "pot_plant", "decorative_plant"),
    "bookshelf": ("bookcase", "book_shelf", "bookshelves"),
    "wardrobe": ("closet", "armoire"),
    "nightstand": ("bedside_table", "night_stand", "night_table"),
    "rug": ("carpet", "mat", "area_rug", "floor_rug"),
    "fridge": ("refrigerator", "large_fridge"),
    "window": ("windowpane", "window_pane", "bay_window", "french_window", "picture_window", "casement"),
    "lamp": ("floor_lamp", "standing_lamp", "standard_lamp", "table_lamp", "desk_lamp", "reading_lamp",
             "bedside_lamp"),
    "sink": ("basin", "washbasin", "wash_basin", "kitchen_sink", "vanity_unit"),
    "stove": ("cooker", "hob", "cooktop", "gas_stove"),
    "oven": ("microwave_oven",),
    "toilet": ("wc", "loo", "lavatory"),
    "bathtub": ("bath_tub", "tub"),
    "fireplace": ("hearth", "mantelpiece", "fire_place"),
    "dresser": ("chest_of_drawers", "drawers"),
}
#: Labels that cover the floor: flat, walked on, neither floor raster nor obstacle.
FLOOR_COVER_CLASSES = frozenset({"rug"})

_WORD_TO_CLASS = {word: name for name, words in CLASS_WORDS.items() for word in words}
_WORD_TO_CLASS.update({name: name for name in CLASS_WORDS})


#: Words modelling tools and game engines put around an object's name that say nothing of its class:
#: sides and copies (``Chair_L``, ``Window_W``, ``Door_B``) and mesh bookkeeping (``Sofa_geo``,
#: ``SM_Couch_01``, ``bed_LOD0``). :func:`label_key` drops them at the ends of a name.
NAME_NOISE_SUFFIXES = frozenset(
    {"l", "r", "left", "right", "n", "s", "e", "w", "north", "south", "east", "west", "front", "back", "rear",
     "a", "b", "c", "d", "geo", "geom", "geometry", "mesh", "msh", "grp", "group", "shape", "obj", "model",
     "mdl", "lod", "low", "high", "hi", "lo", "copy", "inst", "instance", "final"})
NAME_NOISE_PREFIXES = frozenset({"sm", "geo", "mesh", "prop", "mdl", "obj"})
#: Words describing an object after its class (``DiningTable_Oak``, ``Bed_Double``, ``Sofa_3_Seater``,
#: ``Chair_White``): its material, colour, size or style. :func:`label_key` drops them at the end of a name,
#: as it drops naming noise. ("light" and "dark" are not among them: ``Ceiling_Light`` is a light.)
NAME_DESCRIPTION_SUFFIXES = frozenset(
    {"oak", "pine", "walnut", "beech", "birch", "teak", "ash", "maple", "wood", "wooden", "metal", "steel", "chrome",
     "iron", "glass", "leather", "fabric", "velvet", "linen", "marble", "stone", "plastic", "rattan", "wicker",
     "white", "black", "grey", "gray", "brown", "beige", "cream", "red", "blue", "green", "yellow",
     "small", "large", "big", "tall", "round", "square", "double", "single", "twin", "queen", "king", "seater",
     "modern", "vintage", "classic", "design", "designer", "antique", "retro", "rustic", "industrial", "nordic",
     "scandinavian", "kids", "child", "folding", "padded", "upholstered", "cushioned", "corner"})
#: Things named after the furniture they belong to or stand by (``Table_Lamp``, ``Sofa_Cushion``, ``TV_Stand``,
#: ``Door_Handle``): a name ending in one is not the furniture its first word names.
OTHER_THINGS = frozenset(
    {"lamp", "light", "cushion", "pillow", "leg", "legs", "arm", "arms", "sheet", "sheets", "cover", "cloth",
     "blanket", "throw", "runner", "remote", "shade", "handle", "knob", "mirror", "clock", "vase", "book", "books",
     "cup", "mug", "plate", "bowl", "tray", "box", "basket", "stand", "unit", "cabinet", "console", "mount",
     "bracket", "shelf", "rack", "lock", "hinge", "curtain", "blind", "rail", "mat", "rug"})
#: Words that, after a number, say how many or how big (``Sofa_3_Seat``, ``Bed_180_cm``, ``Table_4p``).
_COUNT_UNITS = frozenset({"seat", "seats", "seater", "seaters", "person", "persons", "people", "p", "cm", "mm", "m"})
#: Where a name breaks into words: camel case (``CoffeeTable``, ``TVStand``) and a number ending a word
#: (``Chair2``, ``LOD0``; not ``Room2Chair``).
_WORD_BREAK = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])|(?<=[A-Za-z])(?=\d+(?![A-Za-z\d]))")


def label_key(text: str) -> str:
    """Return ``text`` as a label key: camel case split, numbers and naming noise dropped, ``_`` joined.

    ``"Chair_1"`` -> ``"chair"``, ``"couch.001"`` -> ``"couch"``, ``"KitchenCounter_2"`` ->
    ``"kitchen_counter"``, ``"TV"`` -> ``"tv"``, ``"easy chair"`` -> ``"easy_chair"``,
    ``"Window_W"`` -> ``"window"``, ``"SM_Sofa_02_geo"`` -> ``"sofa"`` (:data:`NAME_NOISE_SUFFIXES`),
    ``"DiningTable_Oak"`` -> ``"dining_table"``, ``"Bed_Double"`` -> ``"bed"`` (:data:`NAME_DESCRIPTION_SUFFIXES`).
    A name that is nothing but noise keeps its first word (``"Back"`` -> ``"back"``). A number ending a
    word is a word of its own (``"Bed_LOD0"`` -> ``bed lod 0`` -> ``"bed"``); a size or count at the end
    goes too (``"Sofa_3seat"``, ``"Bed_160x200"``, ``"Sofa_3_Seat"`` -> ``"sofa"``).
    """
    stem = _WORD_BREAK.sub("_", text.strip())
    words = [word for word in re.split(r"[^a-z0-9]+", stem.lower()) if word] or ["object"]
    end = len(words)
    while end > 1 and (words[end - 1][0].isdigit() or words[end - 1] in NAME_NOISE_SUFFIXES | NAME_DESCRIPTION_SUFFIXES
                       or (words[end - 1] in _COUNT_UNITS and words[end - 2][0].isdigit())):
        end -= 1
    begin = 0
    while begin < end - 1 and words[begin] in NAME_NOISE_PREFIXES:
        begin += 1
    return "_".join(words[begin:end])


def canonical_class(label: str) -> str:
    """Return the canonical class of a label or phrase, or its key when no class is known.

    A known word maps to its class (``"settee"`` -> ``"sofa"``); otherwise the last word
    that is a known class names it (``"dining_chair"`` is a chair, ``"oak_coffee_table"`` a
    coffee table: the longest known tail wins). Tools that name the class first are read back to
    front when that spells a known word (``"Chair_Dining"``, ``"Table_Coffee"``), else by the longest
    known head (``"Armchair_Wing"``, ``"Desk_Hutch"``) unless the name ends in a thing of its own
    (:data:`OTHER_THINGS`: ``"Table_Lamp"``, ``"Sofa_Cushion"``, ``"TV_Stand"`` keep their own key).
    """
    key = label_key(label)
    words = key.split("_")
    for start in range(len(words)):
        tail = "_".join(words[start:])
        if tail in _WORD_TO_CLASS:
            return _WORD_TO_CLASS[tail]
    backwards = "_".join(words[::-1])
    if backwards in _WORD_TO_CLASS:
        return _WORD_TO_CLASS[backwards]
    if words[-1] not in OTHER_THINGS:
        for end in range(len(words) - 1, 0, -1):
            head = "_".join(words[:end])
            if head in _WORD_TO_CLASS:
                return _WORD_TO_CLASS[head]
    return key


def same_class(a: str, b: str) -> bool:
    """Return whether labels or phrases ``a`` and ``b`` name the same class of object."""
    return canonical_class(a) == canonical_class(b)
