"""Scene labels and grounding: phrases -> scene labels -> concrete instances.

One lexicon serves the parser, the bracket reader and the validator, so a word
means the same object whichever backend produced it.
"""

from __future__ import annotations

from collections.abc import Mapping

import re
import unicodedata
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from pipeline.errors import OrderError
from pipeline.plot.orders import Order
from pipeline.scene.vocabulary import canonical_class

# Word or phrase (normalised) -> labels meaning the same thing, best first.
SYNONYMS: dict[str, tuple[str, ...]] = {
    "couch": ("sofa",), "settee": ("sofa",), "loveseat": ("sofa",), "love_seat": ("sofa",),
    "divan": ("sofa",), "sofa_bed": ("sofa",),
    "telly": ("tv",), "television": ("tv",), "tele": ("tv",), "tv_set": ("tv",), "tv_screen": ("tv",),
    "flat_screen": ("tv",), "flatscreen": ("tv",), "screen": ("tv",), "television_set": ("tv",),
    "bookcase": ("bookshelf",), "bookshelves": ("bookshelf",), "shelf": ("bookshelf",),
    "shelves": ("bookshelf",), "book_shelf": ("bookshelf",),
    "closet": ("wardrobe",), "cupboard": ("wardrobe",), "armoire": ("wardrobe",), "dresser": ("wardrobe",),
    "bedside_table": ("nightstand",), "night_stand": ("nightstand",), "bedside": ("nightstand",),
    "nightstand": ("nightstand",), "night_table": ("nightstand",),
    "doorway": ("door",), "entrance": ("door",), "front_door": ("door",), "exit": ("door",),
    "entry": ("door",), "threshold": ("door",),
    "houseplant": ("plant",), "pot_plant": ("plant",), "potted_plant": ("plant",), "fern": ("plant",),
    "ficus": ("plant",), "flower": ("plant",), "flowers": ("plant",),
    "floor_lamp": ("lamp",), "light": ("lamp",), "standing_lamp": ("lamp",),
    "recliner": ("armchair", "chair"), "easy_chair": ("armchair",), "arm_chair": ("armchair",),
    "seat": ("chair", "armchair", "sofa", "stool", "bench"),
    "chair": ("chair", "armchair", "stool"),
    "stool": ("stool", "chair"),
    "table": ("table", "coffee_table", "desk"),
    "coffee_table": ("coffee_table", "table"),
    "desk": ("desk", "table"),
    "bar": ("counter",), "register": ("counter",), "till": ("counter",), "countertop": ("counter",),
    "counter": ("counter", "countertop"),
    "mattress": ("bed",), "bunk": ("bed",),
    "windowsill": ("window",), "window_sill": ("window",),
    "rug": ("rug", "floor"), "carpet": ("carpet", "rug", "floor"), "mat": ("mat", "rug", "floor"),
    "ground": ("floor",),
}

SITTABLE = ("chair", "armchair", "sofa", "stool", "bench", "bed")
LIEABLE = ("bed", "sofa")


@lru_cache(maxsize=16384)
def normalise(phrase: str) -> str:
    """Return a phrase as a label key: lower case, no article, words joined by ``_``.

    Parameters
    ----------
    phrase : str
        E.g. ``"the Coffee Table"``, ``"shower-stall"``.

    Returns
    -------
    str
        E.g. ``"coffee_table"``, ``"shower_stall"``.
    """
    # "café" is "cafe": accents folded away before the letters are kept
    folded = "".join(c for c in unicodedata.normalize("NFKD", phrase.lower()) if not unicodedata.combining(c))
    words = re.findall(r"[a-z0-9]+", folded)
    while words and words[0] in ("the", "a", "an", "his", "her", "their", "its"):
        words = words[1:]
    return "_".join(words)


@lru_cache(maxsize=16384)
def class_of(phrase: str) -> str:
    """Return the object class a label or phrase names (``pipeline.scene.vocabulary.canonical_class``, cached:
    the parser asks it of every label for every noun)."""
    return canonical_class(phrase)


@dataclass(frozen=True)
class SceneLabels:
    """The scene's object labels and the instance names under each label.

    Parameters
    ----------
    instances : dict of str to list of str
        Label -> instance (prim) names, e.g. ``{"chair": ["Chair_01", "Chair_02"]}``.
    centres : mapping of str to (2,) float
        Instance name -> the centre of its footprint (x, y), metres, world space (Z up); empty when the
        labels come without geometry (then nothing is chosen by distance).
    places : mapping of str to tuple of str, or None
        Room word (``pipeline.scene.rooms.ROOM_WORDS``) -> its places' instances (``Rooms/Bedroom``, under
        ``/Shot/Scene``), best first; None when the scene's rooms are unknown.
    rooms : int
        How many rooms the places lie in (0 when unknown).
    anchors : mapping of str to tuple of str
        A place's instance -> the instances of the objects that name it (the kitchen's counters): where it is.
    """

    instances: dict[str, list[str]]
    centres: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    places: Mapping[str, tuple[str, ...]] | None = None
    rooms: int = 0
    anchors: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        """Return the labels in the scene, as given."""
        return list(self.instances)

    def find(self, phrase: str) -> str | None:
        """Return the label spelled like ``phrase`` (case, spaces, ``-``/``_`` ignored), or None."""
        key = normalise(phrase)
        for label in self.instances:
            if normalise(label) == key:
                return label
        return None

    def find_class(self, phrase: str) -> str | None:
        """Return the label spelled like ``phrase``, else the one of the same class that shares the most words
        with it, the first on a tie (``sofa`` finds ``couch`` and back, ``chair`` finds ``dining_chair``,
        ``kitchen island`` finds ``island_kitchen`` before ``cabinet_lower``), or None."""
        spelled = self.find(phrase)
        if spelled:
            return spelled
        own, words = class_of(phrase), set(normalise(phrase).split("_"))
        same = (label for label in self.instances if class_of(label) == own)
        return max(same, key=lambda label: len(words & set(label.split("_"))), default=None)

    def seat_at(self, place: str | None, classes: tuple[str, ...]) -> str | None:
        """Return the label of the seat one takes "at" ``place`` (a desk, a table, a counter), or None.

        Upright seats (chair, stool, bench: found by class, so ``chair`` finds ``office_chair``) before
        soft ones; among them the label with an instance nearest an instance of ``place`` ("sits at the
        desk": the office chair under it, not a dining chair across the room; "at the counter": a bar
        stool). In a room's place ("sits in the living room"), any seat of ``classes`` nearest the objects
        that name it (the sofa). Without positions, the first label of ``classes`` the scene has.

        Parameters
        ----------
        place : str or None
            A key of ``instances`` or of ``places``.
        classes : tuple of str
            Seat class names in preference order (``lexicon.SEAT_AT``).
        """
        found = list(dict.fromkeys(label for name in classes if (label := self.find_class(name))))
        upright = [label for label in self.instances if class_of(label) in ("chair", "stool", "bench")]
        if place in (self.places or {}):
            # "is sitting in the kitchen": any seat of ``classes``, the one nearest what names the room
            upright = [label for label in self.instances if class_of(label) in classes]
        near = [self.centres[n] for n in self.located(place) if n in self.centres]
        placed = [label for label in upright if any(n in self.centres for n in self.instances[label])]
        if not near or not placed:
            return found[0] if found else None
        return min(placed, key=lambda label: self.gap(self.instances[label], place))

    def located(self, label: str | None) -> list[str]:
        """Return the instances that say where ``label`` is: its own, or for a room word its places' anchors."""
        if label in self.instances:
            return list(self.instances[label])
        return [name for place in (self.places or {}).get(label, ()) for name in self.anchors.get(place, ())]

    def gap(self, names, place: str | None) -> float:
        """Return the least distance (metres) between the centre of one of the instances ``names`` and the
        centre of an instance of the label ``place`` (:meth:`located`); inf where no such pair is known."""
        return min((float(np.hypot(a[0] - b[0], a[1] - b[1]))
                    for a in (self.centres[n] for n in self.located(place) if n in self.centres)
                    for b in (self.centres[n] for n in names if n in self.centres)), default=float("inf"))

    def known(self, target: str) -> bool:
        """Return whether ``target`` is a label of the scene or one of its room words (a place)."""
        return target in self.instances or target in (self.places or {})

    def place(self, phrase: str) -> tuple[str | None, str | None]:
        """Return the place a room word names in a scene of several rooms, and what to say when it names none.

        Returns
        -------
        place : str or None
            The room word, a key of ``places``, when the phrase names one and the scene has more than
            one room (in a one-room scene a room word is the room itself: the parser keeps it a place
            without a target, "walks into the living room" an entrance, as before).
        missing : str or None
            Where the phrase is a room word the scene (whose rooms are known) has no place for: the
            repair line ("no kitchen in this scene: ...").
        """
        from pipeline.scene.rooms import room_word

        word = room_word(phrase)
        if word is None or self.places is None:
            return None, None
        if word not in self.places:
            known = ", ".join(w.replace("_", " ") for w in self.places) or "none named"
            return None, (f"no {word.replace('_', ' ')} in this scene (its rooms: {known}): '{phrase}' names no "
                          "room here; read as if the plot named no place")
        return (word, None) if self.rooms > 1 else (None, None)

    def sittable(self) -> list[str]:
        """Return the labels one can sit on, in preference order."""
        return list(dict.fromkeys(label for name in SITTABLE if (label := self.find_class(name))))

    def lieable(self) -> list[str]:
        """Return the labels one can lie on, in preference order."""
        return list(dict.fromkeys(label for name in LIEABLE if (label := self.find_class(name))))


def lexicon_label(phrase: str, labels: SceneLabels) -> str | None:
    """Return the scene label ``phrase`` names exactly or by the synonym lexicon, or None.

    Parameters
    ----------
    phrase : str
        A noun or noun phrase ("couch", "coffee table", "the telly").
    labels : SceneLabels
        The scene's labels.

    Returns
    -------
    str or None
        A key of ``labels.instances``.
    """
    key = normalise(phrase)
    if not key:
        return None
    exact = labels.find(key)
    if exact:
        return exact
    # "chair" in a room with a dining_chair and an armchair is the dining chair: its own class first
    own = labels.find_class(key)
    if own:
        return own
    candidates = list(SYNONYMS.get(key, ()))
    if key.endswith("s") and not candidates:
        candidates = [key[:-1], *SYNONYMS.get(key[:-1], ())]
    for candidate in candidates:
        found = labels.find(candidate) or labels.find_class(candidate)
        if found:
            return found
    return None


def resolve_label(phrase: str, labels: SceneLabels, use_embedding: bool = True) -> tuple[str | None, str]:
    """Return the label ``phrase`` means and how it was found.

    Parameters
    ----------
    phrase : str
        The target as written.
    labels : SceneLabels
        The scene's labels.
    use_embedding : bool
        Fall back on sentence-embedding similarity (loads the model on first use).

    Returns
    -------
    label : str or None
        A key of ``labels.instances``; None when nothing means the same.
    how : str
        ``"exact"`` (a label, or a place's own room word), ``"synonym"``, ``"room"`` (another word for a
        room: :meth:`SceneLabels.place`), ``"embedding"`` or ``"none"``.
    """
    if labels.find(phrase):
        return labels.find(phrase), "exact"
    found = lexicon_label(phrase, labels)
    if found:
        return found, "synonym"
    place, _ = labels.place(phrase)
    if place:
        return place, "exact" if place == phrase else "room"
    if use_embedding and labels.instances:
        from pipeline.text.embed import best_label

        found, _ = best_label(phrase, labels.labels)
        if found:
            return found, "embedding"
    return None, "none"


def require_label(phrase: str, labels: SceneLabels, where: str, use_embedding: bool = True) -> tuple[str, str]:
    """Return the label ``phrase`` means and how it was found, or raise listing the labels.

    Parameters
    ----------
    phrase : str
        The target as written ("grand piano", "telly").
    labels : SceneLabels
        The scene's labels.
    where : str
        The order or plot the target comes from, for the error.
    use_embedding : bool
        Fall back on sentence-embedding similarity.

    Returns
    -------
    label : str
        A key of ``labels.instances``.
    how : str
        ``"exact"``, ``"synonym"`` or ``"embedding"``.

    Raises
    ------
    OrderError
        No label means the same as ``phrase``.
    """
    label, how = resolve_label(phrase, labels, use_embedding=use_embedding)
    if label is None:
        raise OrderError(
            f"there is no '{phrase}' in the scene and no label means the same; use one of: {', '.join(labels.labels)}",
            where=where,
        )
    return label, how


def choose_instance(
    order: Order, labels: SceneLabels, rng: np.random.Generator, previous: str | None = None,
    near: str | None = None, taken: frozenset = frozenset(),
) -> tuple[Order, str | None]:
    """Return the order with the concrete scene instance it goes to.

    A walk draws one instance of its label at random (upstream: a random instance
    of the class), a walk to a room word one of its places; sit, lie and stand keep the instance of the walk before them. A seat
    taken "at" a place (``near``: "sits at the dining table") is the instance nearest one
    of that place's, where the labels know positions. A seat others take (``taken``) is left to them while
    one is free; one of the label taken by another is company: the seat is the free one nearest that
    place's instance they sit at ("Nora sits at a table. Ben joins her": the chair across her table), or,
    taken at no place, the free one nearest theirs.

    Parameters
    ----------
    order : Order
        A validated order.
    labels : SceneLabels
        The scene's labels and instances.
    rng : numpy.random.Generator
        Seeded from (shot seed, "orders", character, order index).
    previous : str or None
        The instance chosen for the previous order of the same character.
    near : str or None
        The label of the table, desk or counter the seat is taken at (``OrderSet.seats_at``).
    taken : frozenset of str
        The seat instances the other characters take in the shot.

    Returns
    -------
    order : Order
        The same order.
    instance : str or None
        An instance name under ``order.target``; None for random points and
        interactions.
    """
    if order.kind in ("sit", "lie", "stand"):
        if previous is not None and order.target is not None and previous in labels.instances.get(order.target, ()):
            return order, previous
    if order.kind == "interact" or order.target is None:
        return order, None
    names = labels.instances.get(order.target) or list((labels.places or {}).get(order.target, ()))
    if not names:
        return order, None
    free = [n for n in names if n not in taken] or names
    draw = free[int(rng.integers(len(free)))]
    company = [n for n in names if n in taken and n in labels.centres]
    gaps = [labels.gap((n,), near) for n in free]
    if min(gaps) == float("inf"):
        if not company:
            return order, draw
        # "Amy joins him at the table and sits down too": the free seat nearest his
        return order, min(free, key=lambda n: _apart(labels, n, company[0]))
    spots = [n for n in labels.located(near) if n in labels.centres]
    if company and spots:
        theirs = min(spots, key=lambda spot: _apart(labels, spot, company[0]))
        gaps = [_apart(labels, n, theirs) for n in free]
    return order, free[int(np.argmin(gaps))]


def _apart(labels: SceneLabels, a: str, b: str) -> float:
    """Return the distance between the centres of instances ``a`` and ``b`` (metres; inf where one is unknown)."""
    if a not in labels.centres or b not in labels.centres:
        return float("inf")
    return float(np.hypot(labels.centres[a][0] - labels.centres[b][0], labels.centres[a][1] - labels.centres[b][1]))
