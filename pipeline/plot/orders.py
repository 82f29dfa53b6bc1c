"""Order types shared by every plot backend: ``Order``, ``Repair``, ``OrderSet``.

An order is one step of a character's timeline (paper §3.3, DESIGN §4):
``start`` (first order only: where the character is at frame 0 and in what pose),
``walk`` to a scene label (or to a random point when ``target`` is None),
``sit``/``lie`` on the label walked to just before, ``stand`` up again,
``interact`` with a partner through a text phrased without names, ``act`` out a
single-person action, ``stay`` idling where the character is, or ``leave`` through
the door. Roles, canonical action names and timing between characters (``after``,
``together``) keep who does what to whom and when (issue 13); ``pace`` how fast a walk
goes and ``sentence`` which plot sentence an order came from (session-3 contract).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

KINDS = ("start", "walk", "sit", "lie", "stand", "interact", "act", "stay", "leave")
ROLES = ("actor", "receiver", "mutual")
POSES = ("stand", "sit", "lie")
PACED_KINDS = ("walk", "leave")  # the kinds that walk, so the kinds a pace applies to
#: ``action`` of a ``start`` the writer made an entrance ("walks in from the door", "enters"): the staging
#: brings the character in from beyond the door; a start without it stands where it is, seen
ENTRANCE = "enter"


@dataclass(frozen=True)
class Order:
    """One order of one character.

    Parameters
    ----------
    kind : str
        One of ``KINDS``.
    target : str or None
        Scene label walked to / sat or lain on / started at / left through; None for a
        random point (walk) or a sensible default (start: near the first target).
    text : str or None
        ``interact``: description without names; ``act``: the writer's words; ``start``: the words
        of the clause that placed the character ("stands by the door"), None when no sentence did.
    partner : str or None
        ``interact``: the other character; ``act``: the character it is done to or for
        ("nods at Nina", the kneel of "kneels down and proposes to Amy"), None if nobody;
        ``walk``: the character walked to ("walks over to Amy"; ``target`` is where the plot
        last put them, None if nowhere: the staging walks to wherever they are).
    role : str or None
        ``interact`` only: ``actor`` (the subject of "Jack slaps Amy"), ``receiver``
        (its object) or ``mutual`` ("they hug").
    action : str or None
        ``act``/``interact``: canonical clip name ("nod", "slap", "hug"); None when the
        library has no such action (the writer's words stay in ``text``). ``start``:
        ``ENTRANCE`` when the writer made it an entrance, else None.
    pose : str or None
        ``start`` only: ``stand``, ``sit`` or ``lie`` at ``target`` on frame 0.
    hold : bool
        ``stay`` only: idle until the shot ends ("the whole time").
    after : tuple of (str, int)
        (character, order index) pairs this order starts after the END of.
    together : tuple of (str, int)
        (character, order index) pairs this order starts with ("while", "meanwhile").
    pace : float or None
        ``walk``/``leave`` only (an entrance's walk in included): walking speed relative to the
        character's ordinary walk (1.0; "strolls" 0.75, "runs" 2.0); None for an ordinary walk.
    sentence : int or None
        0-based index of the plot sentence the order came from; None for orders no sentence
        gave (bracket or LLM orders, and the validator's repairs on them).
    """

    kind: str
    target: str | None = None
    text: str | None = None
    partner: str | None = None
    role: str | None = None
    action: str | None = None
    pose: str | None = None
    hold: bool = False
    after: tuple[tuple[str, int], ...] = ()
    together: tuple[tuple[str, int], ...] = ()
    pace: float | None = None
    sentence: int | None = None

    def to_json(self) -> dict:
        """Return the order's JSON row (``target_path`` left None for the wiring).

        Returns
        -------
        dict
            ``{kind, target, target_path, text, partner, role, action, pose, hold,
            after, together, pace, sentence}``; after/together as lists of ``[character, index]``.
        """
        return {"kind": self.kind, "target": self.target, "target_path": None, "text": self.text,
                "partner": self.partner, "role": self.role, "action": self.action, "pose": self.pose,
                "hold": self.hold, "after": [list(pair) for pair in self.after],
                "together": [list(pair) for pair in self.together], "pace": self.pace,
                "sentence": self.sentence}

    @classmethod
    def from_json(cls, row: dict) -> Order:
        """Return the order of a JSON row (``to_json`` or ``read_orders``; missing keys: defaults)."""
        return cls(row["kind"], row.get("target"), row.get("text"), row.get("partner"), row.get("role"),
                   row.get("action"), row.get("pose"), bool(row.get("hold", False)),
                   tuple((name, int(index)) for name, index in row.get("after", ())),
                   tuple((name, int(index)) for name, index in row.get("together", ())),
                   None if row.get("pace") is None else float(row["pace"]),
                   None if row.get("sentence") is None else int(row["sentence"]))


@dataclass(frozen=True)
class Repair:
    """One change the parser or validator made, so nothing changes silently.

    Parameters
    ----------
    character : str or None
        Whose list was changed; None for a change to the whole set.
    index : int or None
        Position in that list (in the list as it was when changed).
    rule : str
        Short rule name, e.g. ``stand-after-seat``.
    message : str
        One human line saying what was done and why.
    """

    character: str | None
    index: int | None
    rule: str
    message: str


@dataclass
class OrderSet:
    """Every character's orders for one plot, and the repairs made on the way.

    Parameters
    ----------
    characters : dict of str to list of Order
        Character name -> orders, in plot order.
    repairs : list of Repair
        Every change made by parsing or validation.
    plot : str
        The plot text the orders came from ("" for hand-written orders).
    genders : dict of str to str
        Name -> "male"/"female" where known (the parser discovers them).
    seats_at : dict of (str, str) to str
        (Character, seat label) -> the label of the table, desk or counter the plot sits them "at" on it
        ("Maya sits at the dining table": ``{("Maya", "chair"): "dining_table"}``); the seat's instance
        is the one nearest it (:func:`pipeline.plot.labels.choose_instance`).
    """

    characters: dict[str, list[Order]]
    repairs: list[Repair] = field(default_factory=list)
    plot: str = ""
    genders: dict[str, str] = field(default_factory=dict)
    seats_at: dict[tuple[str, str], str] = field(default_factory=dict)

    def to_json(self) -> dict:
        """Return the JSON shape of issue 3 (``target_path`` left None for the wiring).

        Returns
        -------
        dict
            ``{"characters": {name: [Order.to_json rows]},
            "repairs": [{character, index, rule, message}]}``
        """
        return {
            "characters": {name: [order.to_json() for order in orders] for name, orders in self.characters.items()},
            "repairs": [asdict(repair) for repair in self.repairs],
        }
