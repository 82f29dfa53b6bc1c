"""The paper's bracket syntax for orders, read and written.

One list per character, e.g.::

    Amy: [None | sofa | sit | HHI: the two people greet each other by shaking hands.]
    Jack: [chair | sit | HHI: the two people greet each other by shaking hands.]

Elements: ``None`` (walk to a random point), an object label (walk to it),
``sit``/``lie`` (on the object walked to before), ``stand``, ``HHI: text``
(interact). Anything else is not an order: it is dropped and recorded as a repair,
as the paper's order revision does (Fig. 17 drops ``smile`` and ``drink``).
"""

from __future__ import annotations

import re

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels, lexicon_label
from pipeline.plot.orders import Order, OrderSet, Repair

_NAMED_LIST = re.compile(
    r"^\s*\**\s*([A-Z][\w'-]*(?: [A-Z][\w'-]*)?)\s*(?:\((?:male|female|m|f)\))?\s*\**\s*:\s*\**\s*"
    r"(?:motions?(?: order)?(?: list)?\s*:\s*)?\[(.*)\]",
    re.I,
)
_BARE_LIST = re.compile(r"\[([^\[\]]*)\]")
_MOVE = re.compile(
    r"^(?:walk|walks|go|goes|move|moves|head|heads|run|runs|return|returns)\s+"
    r"(?:(?:over|back|up|out)\s+)?(?:to|towards?|through|into|near|by|in front of|next to|to the)\s+(.+)$",
    re.I,
)
_SEAT = re.compile(r"^(sit|lie|lay)(?:\s+(?:down|back))?(?:\s+(?:on|in|at|onto)\s+(.+))?$", re.I)
_STAND = re.compile(r"^(stand|stand up|get up|rise)(?:\s+from\s+(.+))?$", re.I)
# First words that make an element an action rather than an object (Fig. 16
# prohibits them outside 'HHI:'); the element is dropped, not guessed at.
_ACTION_WORDS = frozenset(
    "smile smiles drink drinks eat eats look looks turn turns pick picks talk talks wave waves nod nods laugh "
    "laughs cry cries read reads watch watches open opens close closes write writes type types cook cooks "
    "stare stares think thinks wait waits listen listens sing sings jump jumps call calls point points clap "
    "claps hold holds take takes put puts grab grabs throw throws hug hugs kiss kisses shake shakes dance "
    "dances walk walks go goes run runs sleep sleeps rest rests relax relaxes leave leaves enter enters "
    "play plays use uses check checks answer answers pour pours wash washes clean cleans".split()
)


def _element(raw: str, previous_target: str | None, labels: SceneLabels | None) -> tuple[Order | None, str]:
    """Return the order an element means (None to drop) and a note for a repair ('' if verbatim)."""
    element = raw.strip().strip("\"'`").strip()
    if re.match(r"^hhi\s*:", element, re.I):
        return Order("interact", None, re.sub(r"^hhi\s*:\s*", "", element, flags=re.I).strip()), ""
    element = element.rstrip(".").strip()
    lowered = element.lower()
    if lowered in ("none", "null", "random", ""):
        return (Order("walk"), "") if lowered else (None, "removed an empty element")
    if re.match(r"^\[?\s*-?\d", element):
        raise OrderError(f"coordinates '{element}' are not supported; name a scene object or None", where="orders")
    if labels is not None and labels.find(element):
        return Order("walk", labels.find(element)), ""
    seat = _SEAT.match(element)
    if seat:
        kind = "lie" if seat.group(1).lower() in ("lie", "lay") else "sit"
        target = seat.group(2) or previous_target
        note = "" if lowered in ("sit", "lie") else f"read '{element}' as {kind}"
        return Order(kind, target), note
    stand = _STAND.match(element)
    if stand:
        return Order("stand"), "" if lowered == "stand" else f"read '{element}' as stand"
    move = _MOVE.match(element)
    if move:
        return Order("walk", move.group(1).strip()), f"read '{element}' as a walk to '{move.group(1).strip()}'"
    first_word = lowered.split()[0]
    if first_word in _ACTION_WORDS and not (labels is not None and lexicon_label(element, labels)):
        return None, f"removed '{element}': only None, object names, sit, lie, stand and HHI: are orders"
    return Order("walk", element), ""


def _parse_list(name: str, body: str, labels: SceneLabels | None, repairs: list[Repair]) -> list[Order]:
    orders: list[Order] = []
    previous_target: str | None = None
    for index, raw in enumerate(body.split("|")):
        order, note = _element(raw, previous_target, labels)
        if note:
            repairs.append(Repair(name, index, "bracket-element", note))
        if order is None:
            continue
        if order.kind == "walk":
            previous_target = order.target
        orders.append(order)
    return orders


def parse_orders(text: str, labels: SceneLabels | None = None, names: list[str] | None = None) -> OrderSet:
    """Return the orders written in bracket syntax (not yet validated).

    Parameters
    ----------
    text : str
        Lines ``Name: [a | b | ...]`` (``Name (female): Motions: [...]`` also reads);
        or bare ``[...]`` lists when ``names`` says whose they are, in order.
    labels : SceneLabels, optional
        Scene labels, to tell an object from a prohibited action word.
    names : list of str, optional
        Character names for bare lists (upstream: 1st list Amy, 2nd Jack).

    Returns
    -------
    OrderSet
        Orders per character; dropped or reinterpreted elements are in ``repairs``.

    Raises
    ------
    OrderError
        No list in the text, a character listed twice, or coordinates.
    """
    repairs: list[Repair] = []
    characters: dict[str, list[Order]] = {}
    lists = [(m.group(1).strip(), m.group(2)) for line in text.splitlines() if (m := _NAMED_LIST.match(line))]
    lists = [(name, body) for name, body in lists if name.lower() not in ("motions", "motion order list", "output")]
    if not lists and names:
        bare = _BARE_LIST.findall(text)
        lists = list(zip(names, bare))
    if not lists:
        raise OrderError(
            "no order list found: expected lines like 'Jack: [None | sofa | sit | HHI: ...]'", where="orders"
        )
    for name, body in lists:
        if name in characters:
            raise OrderError(f"{name} has two order lists; give each character one line", where=f"orders/{name}")
        characters[name] = _parse_list(name, body, labels, repairs)
    return OrderSet(characters, repairs, "")


def _format_order(order: Order) -> str:
    if order.kind == "walk":
        return order.target or "None"
    if order.kind == "interact":
        return f"HHI: {order.text}"
    return order.kind


def format_orders(orderset: OrderSet) -> str:
    """Return the orders in bracket syntax, one ``Name: [...]`` line per character.

    Parameters
    ----------
    orderset : OrderSet
        Orders to write.

    Returns
    -------
    str
        Text that ``parse_orders`` reads back to the same orders.
    """
    return "".join(
        f"{name}: [{' | '.join(_format_order(order) for order in orders)}]\n"
        for name, orders in orderset.characters.items()
    )
