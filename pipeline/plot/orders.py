"""Order types shared by every plot backend: ``Order``, ``Repair``, ``OrderSet``.

An order is one step of a character's timeline (paper §3.3, DESIGN §4):
``walk`` to a scene label (or to a random point when ``target`` is None),
``sit``/``lie`` on the label walked to just before, ``stand`` up again, or
``interact`` with a partner through a text phrased without names.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

KINDS = ("walk", "sit", "lie", "stand", "interact")


@dataclass(frozen=True)
class Order:
    """One order of one character.

    Parameters
    ----------
    kind : str
        One of ``walk``, ``sit``, ``lie``, ``stand``, ``interact``.
    target : str or None
        Scene label walked to / sat or lain on; None for a random point.
    text : str or None
        Interaction description without names (``interact`` only).
    partner : str or None
        The other character of an interaction (``interact`` only).
    """

    kind: str
    target: str | None = None
    text: str | None = None
    partner: str | None = None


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
    """

    characters: dict[str, list[Order]]
    repairs: list[Repair] = field(default_factory=list)
    plot: str = ""
    genders: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict:
        """Return the JSON shape of issue 3 (``target_path`` left None for the wiring).

        Returns
        -------
        dict
            ``{"characters": {name: [{kind, target, target_path, text, partner}]},
            "repairs": [{character, index, rule, message}]}``
        """
        return {
            "characters": {
                name: [
                    {
                        "kind": order.kind,
                        "target": order.target,
                        "target_path": None,
                        "text": order.text,
                        "partner": order.partner,
                    }
                    for order in orders
                ]
                for name, orders in self.characters.items()
            },
            "repairs": [asdict(repair) for repair in self.repairs],
        }
