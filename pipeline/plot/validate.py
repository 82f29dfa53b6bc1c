"""The order rules of paper Fig. 16, enforced in code, with upstream's safe repairs.

``validate_and_repair`` runs on every backend's output (parser, bracket file,
LLM); ``check_valid`` states the same rules as a predicate. Every change is
recorded as a ``Repair``; what cannot be repaired raises ``OrderError``.
"""

from __future__ import annotations

import re
from dataclasses import replace
from itertools import combinations

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels, normalise, require_label
from pipeline.plot.lexicon import (RISING_RECEIVER, SEATED_ACTIONS, SEATED_ACTOR, SEATED_BESIDE, SEATED_INTERACTIONS,
                                   SEATED_RECEIVER)
from pipeline.plot.orders import ENTRANCE, KINDS, PACED_KINDS, POSES, ROLES, Order, OrderSet, Repair

SEAT_KINDS = ("sit", "lie")
_ING = {"sit": "sitting", "lie": "lying"}
# kinds a character does on its feet: a seated one stands up first (acts: unless done in the seat)
STANDING_KINDS = ("walk", "interact", "act", "leave")


def _needs_feet(order: Order, seated: Order | None = None, beside: bool = False) -> bool:
    """Return whether an order is done standing (a seated character, ``seated`` its sit or lie, stands up first);
    ``beside``: an interaction two sitters play in their seats (``_seated_beside``)."""
    if beside:
        return False
    if order.kind == "act":
        return order.action is not None and order.action not in SEATED_ACTIONS
    if order.kind == "interact" and order.action in SEATED_INTERACTIONS:
        return False  # "they talk" on the sofa
    if order.kind == "interact" and seated is not None and (
            order.action in SEATED_RECEIVER and order.role == "receiver"
            or order.action in SEATED_ACTOR and order.role == "actor" and seated.kind == "sit"):
        return False  # kissed, handed a cup where she sits or lies; hands it over from her seat
    return order.kind in STANDING_KINDS and not _gets_up(order)


def sits_up(order: Order, seated: Order | None) -> bool:
    """Return whether an order sits up where one lies ("Lena is lying on the bed. She sits up."): a sit on
    the bed of the lie, played in place (motion's ``lying.sit_up``), with no stand or walk between."""
    return seated is not None and seated.kind == "lie" and order.kind == "sit" and order.target == seated.target


def _collapsed(order: Order) -> Order | None:
    """Return the sit a collapse ends in ("flops onto the sofa": motion's collapse is a heavy sit onto its
    target, and the character is seated after it), or None for any other order."""
    return Order("sit", order.target) if order.kind == "act" and order.action == "collapse" and order.target else None


def _seated_beside(characters: dict[str, list[Order]]) -> set[tuple[str, int]]:
    """Return the (character, order index) of the interactions both partners play sitting (``SEATED_BESIDE``).

    "Amy sits next to Jack on the sofa and kisses him": a kiss, hug, held hands or arm round the shoulders
    while both sit on the one seat is played in their seats (motion's ``seated_beside``; out of reach,
    motion gets them up), so neither needs a stand before it. The k-th such order of A with B pairs with B's k-th with A.
    """
    sitting: dict[tuple[str, int], str | None] = {}  # the seat sat on at each interaction
    for name, orders in characters.items():
        seated: Order | None = None
        for index, order in enumerate(orders):
            if order.kind == "interact":
                sitting[(name, index)] = seated.target if seated is not None and seated.kind == "sit" else None
                seated = None if _gets_up(order) else seated
            elif order.kind == "start":
                seated = Order(order.pose, order.target) if order.pose in SEAT_KINDS else None
            elif order.kind in SEAT_KINDS:
                seated = order
            elif order.kind == "stand" or _needs_feet(order, seated):
                seated = _collapsed(order)
    beside: set[tuple[str, int]] = set()
    for name, orders in characters.items():
        seen: dict[tuple[str, str], int] = {}
        for index, order in enumerate(orders):
            if order.kind != "interact" or order.action not in SEATED_BESIDE or order.partner not in characters:
                continue
            key = (order.partner, order.action)
            k = seen[key] = seen.get(key, -1) + 1
            theirs = [i for i, o in enumerate(characters[order.partner])
                      if o.kind == "interact" and o.partner == name and o.action == order.action]
            if k < len(theirs) and sitting[(name, index)] is not None \
                    and sitting[(name, index)] == sitting[(order.partner, theirs[k])]:
                beside.add((name, index))
    return beside


def _gets_up(order: Order) -> bool:
    """Return whether an order itself gets a seated character up (the receiver of "helps Amy up")."""
    return order.kind == "interact" and order.action in RISING_RECEIVER and order.role == "receiver"
_POSTURE_WORDS = re.compile(r"\b(sit|sits|sitting|sat|seated|lie|lies|lying|lay|lays|laying|lain)\b", re.I)
_QUOTES = re.compile(r"[\"'`\u2018\u2019\u201c\u201d]")


def _where(name: str, index: int | None) -> str:
    return f"orders/{name}" if index is None else f"orders/{name}/{index}"


def _object_words(labels: SceneLabels | None) -> dict[str, str]:
    if labels is None:
        return {}
    return {normalise(label).replace("_", " "): label for label in labels.labels}


def _text_problem(text: str | None, names: list[str], labels: SceneLabels | None) -> str | None:
    """Return why an interaction text breaks Fig. 16, or None."""
    if not text or not text.strip():
        return "the interaction has no text"
    if _QUOTES.search(text):
        return "the interaction text has quotation marks"
    for name in names:
        if re.search(rf"\b{re.escape(name)}\b", text, re.I):
            return f"the interaction text names {name}"
    if _POSTURE_WORDS.search(text):
        return "the interaction text involves sitting or lying"
    for words, label in _object_words(labels).items():
        if re.search(rf"\b{re.escape(words)}s?\b", text, re.I):
            return f"the interaction text involves the scene object '{label}'"
    return None


def _clean_text(text: str, name: str, index: int, names: list[str], repairs: list[Repair]) -> str:
    """Return the text without an ``HHI:`` prefix, quotes or names (each change recorded)."""
    cleaned = re.sub(r"^\s*HHI\s*:\s*", "", text or "", flags=re.I).strip()
    unquoted = _QUOTES.sub("", cleaned)
    if unquoted != cleaned:
        repairs.append(Repair(name, index, "text-quotes", "removed quotation marks from the interaction text"))
    cleaned = unquoted
    seen = 0
    for other in names:
        pattern = re.compile(rf"\b{re.escape(other)}\b", re.I)
        if pattern.search(cleaned):
            cleaned = pattern.sub("one person" if seen == 0 else "the other person", cleaned)
            seen += 1
            repairs.append(
                Repair(name, index, "text-names", f"replaced the name {other} in the interaction text (Fig. 16: no names)")
            )
    return cleaned


def _ground(target: str, name: str, index: int, labels: SceneLabels, repairs: list[Repair], use_embedding: bool) -> str:
    label, how = require_label(target, labels, _where(name, index), use_embedding=use_embedding)
    if how != "exact":
        repairs.append(Repair(name, index, f"target-{how}", f"target '{target}' is not a scene label: using '{label}'"))
    return label


def _clean_orders(name, orders, names, labels, repairs, use_embedding) -> tuple[list[Order], list[int | None]]:
    """Return orders whose kinds, targets and texts obey the element rules, and where each
    input order went among them (None: removed)."""
    cleaned: list[Order] = []
    kept: list[int | None] = []
    for index, order in enumerate(orders):
        kept.append(len(cleaned))
        if order.kind not in KINDS:
            repairs.append(Repair(name, index, "unknown-kind", f"removed '{order.kind}': only {', '.join(KINDS)} are allowed"))
            kept[-1] = None
            continue
        if order.kind == "start" and cleaned:
            raise OrderError("a start order (where the character is on frame 0) can only come first",
                             where=_where(name, index))
        if order.pace is not None and order.kind in PACED_KINDS and not (
                isinstance(order.pace, (int, float)) and 0 < order.pace < float("inf")):
            raise OrderError(f"pace {order.pace!r} is no walking speed: give a positive factor of the ordinary "
                             "walk (0.5 creeps, 2.0 runs), or none", where=_where(name, index))
        if order.pace is not None and order.kind not in PACED_KINDS:
            repairs.append(Repair(name, index, "stray-pace", f"removed the pace of a {order.kind} order: "
                                  f"only {' and '.join(PACED_KINDS)} orders walk"))
            order = replace(order, pace=None)
        target = order.target
        if target is not None and order.kind != "interact":
            target = _ground(target, name, index, labels, repairs, use_embedding)
        if order.kind == "interact":
            text = _clean_text(order.text or "", name, index, names, repairs)
            problem = _text_problem(text, names, labels)
            if problem:
                raise OrderError(
                    f"{problem}; describe two bodies only, without names, objects, sitting or lying "
                    "(e.g. 'the two people hug each other.')",
                    where=_where(name, index),
                )
            if order.role is not None and order.role not in ROLES:
                raise OrderError(f"role '{order.role}' is not one of {', '.join(ROLES)}", where=_where(name, index))
            cleaned.append(replace(order, target=None, text=text, pose=None, hold=False))
            continue
        keeps_text = order.kind in ("act", "start")  # a start: the words that placed the character
        keeps_partner = order.kind in ("act", "walk")  # a walk: to that character
        if keeps_partner and order.partner is not None and (order.partner not in names or order.partner == name):
            raise OrderError(f"the {order.kind}'s partner '{order.partner}' is not another character; characters: "
                             f"{', '.join(names)}", where=_where(name, index))
        if order.kind == "start" and order.action not in (None, ENTRANCE):
            raise OrderError(f"a start order's action is '{ENTRANCE}' (an entrance) or none, not {order.action!r}",
                             where=_where(name, index))
        if (order.text is not None and not keeps_text) or (order.partner is not None and not keeps_partner) \
                or order.role is not None:
            repairs.append(Repair(name, index, "stray-fields", f"removed text/partner/role from a {order.kind} order"))
        if order.kind == "start" and order.pose not in POSES:
            raise OrderError(f"a start order needs a pose ({', '.join(POSES)}), not {order.pose!r}",
                             where=_where(name, index))
        cleaned.append(replace(order, target=target, text=order.text if keeps_text else None,
                               partner=order.partner if keeps_partner else None,
                               role=None, action=order.action if order.kind in ("act", "start") else None,
                               pose=order.pose if order.kind == "start" else None,
                               hold=order.hold and order.kind == "stay"))
    return cleaned, kept


def _walks_to(order: Order, target: str) -> bool:
    """Return whether an order is a walk to ``target`` (whatever its timing)."""
    return order.kind == "walk" and order.target == target


def _sequence(name: str, orders: list[Order], labels: SceneLabels, repairs: list[Repair],
              pad: str, beside: frozenset[int] = frozenset()) -> tuple[list[Order], list[int | None]]:
    """Return the orders with walks before seats, stands after seats, no stray stands.

    Returns
    -------
    (list of Order, list of int or None)
        The new list, and where each input order went in it (None: removed), so
        timing constraints naming an index can follow it.
    """
    out: list[Order] = []
    moved: list[int | None] = []
    seated: Order | None = None
    for index, order in enumerate(orders):
        if _needs_feet(order, seated, index in beside) and seated is not None:
            out.append(Order("stand", seated.target, sentence=order.sentence))
            repairs.append(Repair(name, index, "stand-after-seat", f"inserted stand: cannot {order.kind} while {_ING[seated.kind]}"))
            seated = None
        if order.kind == "start":
            if order.pose in SEAT_KINDS:
                if order.target is None:
                    raise OrderError(f"a start {order.pose}ting needs something to {order.pose} on",
                                     where=_where(name, index))
                seated = Order(order.pose, order.target)
        elif order.kind == "stand":
            if seated is None:
                repairs.append(Repair(name, index, "stand-without-seat", "removed stand: the character was not sitting or lying"))
                moved.append(None)
                continue
            order = replace(order, target=seated.target)
            seated = None
        elif _gets_up(order):
            seated = None  # "helps Amy up": the interaction stands her
        elif order.kind in SEAT_KINDS:
            target = order.target
            if target is None and out and out[-1].kind == "walk":
                target = out[-1].target
            if target is None:
                choices = labels.sittable() if order.kind == "sit" else labels.lieable()
                if not choices:
                    raise OrderError(
                        f"cannot {order.kind}: nothing in the scene to {order.kind} on; labels: {', '.join(labels.labels)}",
                        where=_where(name, index),
                    )
                target = choices[0]
                repairs.append(Repair(name, index, "seat-target", f"{order.kind} had no object: using '{target}'"))
            if sits_up(replace(order, target=target), seated):
                order = replace(order, target=target)
                seated = order
                moved.append(len(out))
                out.append(order)
                continue
            if seated is not None:
                if seated.kind == order.kind and seated.target == target:
                    repairs.append(Repair(name, index, "duplicate-seat", f"removed a second {order.kind} on '{target}'"))
                    moved.append(len(out) - 1)
                    continue
                out.append(Order("stand", seated.target, sentence=order.sentence))
                repairs.append(Repair(name, index, "stand-after-seat", f"inserted stand before {_ING[order.kind]} again"))
                seated = None
            if not (out and _walks_to(out[-1], target)):
                out.append(Order("walk", target, sentence=order.sentence))
                repairs.append(Repair(name, index, "walk-before-seat", f"inserted walk to '{target}' before {order.kind}"))
            order = replace(order, target=target)
            seated = order
        seated = _collapsed(order) or seated
        moved.append(len(out))
        out.append(order)
    if pad == "upstream":
        opening = 1 if out and out[0].kind == "start" else 0
        added = 0
        first = next((i for i, order in enumerate(out) if order.kind == "interact"), None)
        if first is not None and first < 2:
            added = 2 - first
            repairs.append(Repair(name, 0, "walk-before-interact", f"inserted {added} walk(s) to a random point before the first interaction"))
        elif len(out) <= 1:
            added = 3 - len(out)
            repairs.append(Repair(name, 0, "pad-short-list", f"padded a list of {len(out)} order(s) with walks to random points"))
        out[opening:opening] = [Order("walk")] * added
        moved = [None if i is None else i + added * (i >= opening) for i in moved]
    elif not out:
        out.append(Order("stay", hold=True))
        repairs.append(Repair(name, 0, "idle", f"the plot gives {name} nothing to do: {name} idles for the whole shot"))
    return out, moved


def _retime(characters: dict[str, list[Order]], moved: dict[str, list[int | None]],
            repairs: list[Repair]) -> None:
    """Point every after/together constraint at where its order went (dropping removed ones)."""
    for name, orders in characters.items():
        for index, order in enumerate(orders):
            if not (order.after or order.together):
                continue
            kept = {}
            for field_name in ("after", "together"):
                pairs = []
                for other, other_index in getattr(order, field_name):
                    places = moved.get(other, [])
                    new_index = places[other_index] if 0 <= other_index < len(places) else None
                    if new_index is None:
                        repairs.append(Repair(name, index, "timing-dropped",
                                              f"dropped the timing on {other}'s order {other_index}: that order was removed"))
                    else:
                        pairs.append((other, new_index))
                kept[field_name] = tuple(pairs)
            orders[index] = replace(order, **kept)


def _interactions(orders: list[Order]) -> list[int]:
    return [i for i, order in enumerate(orders) if order.kind == "interact"]


def _assign_partners(characters: dict[str, list[Order]], repairs: list[Repair]) -> None:
    """Fill missing partners: the other character when there are two, else the one other
    character with an unpartnered interaction of the same text at the same rank."""
    names = list(characters)
    for name in names:
        for rank, index in enumerate(_interactions(characters[name])):
            order = characters[name][index]
            if order.partner is not None:
                if order.partner not in characters or order.partner == name:
                    raise OrderError(
                        f"interaction partner '{order.partner}' is not another character; characters: {', '.join(names)}",
                        where=_where(name, index),
                    )
                continue
            if len(names) == 2:
                partner = names[1 - names.index(name)]
            else:
                partner_candidates = [
                    other
                    for other in names
                    if other != name
                    and len(_interactions(characters[other])) > rank
                    and characters[other][_interactions(characters[other])[rank]].partner in (None, name)
                    and characters[other][_interactions(characters[other])[rank]].text == order.text
                ]
                if len(partner_candidates) != 1:
                    who = ", ".join([name, *partner_candidates]) if partner_candidates else name
                    raise OrderError(
                        f"cannot tell who takes part in '{order.text}' ({who}); an interaction has exactly two "
                        "characters: give each interaction a partner",
                        where=_where(name, index),
                    )
                partner = partner_candidates[0]
            characters[name][index] = replace(order, partner=partner)
            repairs.append(Repair(name, index, "partner", f"interaction partner set to {partner}"))


def _match_pairs(characters: dict[str, list[Order]], repairs: list[Repair]) -> None:
    """Make each pair's k-th interactions share one text (the first character's), or raise."""
    for first, second in combinations(characters, 2):
        mine = [i for i in _interactions(characters[first]) if characters[first][i].partner == second]
        theirs = [i for i in _interactions(characters[second]) if characters[second][i].partner == first]
        if len(mine) != len(theirs):
            raise OrderError(
                f"{first} has {len(mine)} interaction(s) with {second} but {second} has {len(theirs)} with {first}; "
                "give both the same interactions in the same order",
                where=_where(first, None),
            )
        for a, b in zip(mine, theirs):
            text = characters[first][a].text
            if characters[second][b].text != text:
                repairs.append(
                    Repair(second, b, "interaction-text", f"interaction text made the same as {first}'s: '{text}'")
                )
                characters[second][b] = replace(characters[second][b], text=text)


def _playable(characters: dict[str, list[Order]]) -> str | None:
    """Return why the interactions cannot be played in one timeline, or None."""
    queues = {name: [orders[i].partner for i in _interactions(orders)] for name, orders in characters.items()}
    heads = dict.fromkeys(queues, 0)
    progress = True
    while progress:
        progress = False
        for name, queue in queues.items():
            if heads[name] < len(queue):
                partner = queue[heads[name]]
                other = queues.get(partner, [])
                if heads.get(partner, 0) < len(other) and other[heads[partner]] == name:
                    heads[name] += 1
                    heads[partner] += 1
                    progress = True
    stuck = [name for name in queues if heads[name] < len(queues[name])]
    if stuck:
        return f"interactions of {', '.join(stuck)} wait on each other in a cycle; put shared interactions in the same order"
    return None


def validate_and_repair(orderset: OrderSet, labels: SceneLabels, use_embedding: bool = True,
                        pad: str = "none") -> OrderSet:
    """Return orders that obey every rule of Fig. 16, repairing what is safe.

    Parameters
    ----------
    orderset : OrderSet
        Any backend's orders.
    labels : SceneLabels
        The scene's labels; unknown targets map to a label meaning the same.
    use_embedding : bool
        Allow sentence-embedding similarity for targets the lexicon does not know.
    pad : str
        ``upstream``: pad short lists and put two walks before a first interaction, with
        walks to random points (the paper's code); ``none``: add nothing (a character the
        plot gives nothing to do idles for the whole shot).

    Returns
    -------
    OrderSet
        New orders; ``repairs`` holds the input's repairs plus one per change.

    Raises
    ------
    OrderError
        No characters, a target existing nowhere, an interaction text that cannot be
        fixed, unmatched interaction counts, or three or more characters in one interaction.
    """
    if not orderset.characters:
        raise OrderError("no characters: the plot must name at least one character", where="orders")
    repairs = list(orderset.repairs)
    names = list(orderset.characters)
    characters, moved = {}, {}
    beside = _seated_beside(orderset.characters)
    for name, orders in orderset.characters.items():
        cleaned, kept = _clean_orders(name, orders, names, labels, repairs, use_embedding)
        seated_indices = frozenset(kept[i] for n, i in beside if n == name and kept[i] is not None)
        characters[name], placed = _sequence(name, cleaned, labels, repairs, pad, seated_indices)
        moved[name] = [None if i is None else placed[i] for i in kept]
    _retime(characters, moved, repairs)
    if len(names) == 1 and _interactions(characters[names[0]]):
        raise OrderError(
            "an interaction needs two characters but the plot has one; add the partner to the cast",
            where=_where(names[0], _interactions(characters[names[0]])[0]),
        )
    _assign_partners(characters, repairs)
    _match_pairs(characters, repairs)
    cycle = _playable(characters)
    if cycle:
        raise OrderError(cycle, where="orders")
    result = OrderSet(characters, repairs, orderset.plot, dict(orderset.genders), dict(orderset.seats_at))
    problems = check_valid(result, labels, pad)
    if problems:
        raise OrderError(f"orders still break the rules after repair: {problems[0]}", where="orders")
    return result


def check_valid(orderset: OrderSet, labels: SceneLabels | None = None, pad: str = "none") -> list[str]:
    """Return every broken rule (empty when the orders are valid).

    Parameters
    ----------
    orderset : OrderSet
        Orders to check.
    labels : SceneLabels, optional
        When given, targets must be labels of this scene.
    pad : str
        ``upstream``: also the paper's length rules (two orders at least, two before
        the first interaction).

    Returns
    -------
    list of str
        One line per broken rule, naming character and index.
    """
    problems: list[str] = []
    names = list(orderset.characters)
    if not names:
        problems.append("no characters")
    beside = _seated_beside(orderset.characters)
    for name, orders in orderset.characters.items():
        if not orders:
            problems.append(f"{name}: no orders")
        first = next((i for i, order in enumerate(orders) if order.kind == "interact"), None)
        if pad == "upstream" and len(orders) < 2:
            problems.append(f"{name}: fewer than two orders")
        if pad == "upstream" and first is not None and first < 2:
            problems.append(f"{name}/{first}: an interaction needs two orders before it")
        seated: Order | None = None
        for index, order in enumerate(orders):
            at = f"{name}/{index}"
            previous = orders[index - 1] if index else None
            if order.kind not in KINDS:
                problems.append(f"{at}: unknown kind '{order.kind}'")
                continue
            if order.pace is not None and (order.kind not in PACED_KINDS or not 0 < order.pace < float("inf")):
                problems.append(f"{at}: pace {order.pace!r} on a {order.kind} order (positive, walk or leave only)")
            if order.kind != "interact":
                if (order.text is not None and order.kind not in ("act", "start")) or order.role \
                        or order.partner is not None and (order.kind not in ("act", "walk")
                                                          or order.partner not in orderset.characters
                                                          or order.partner == name):
                    problems.append(f"{at}: {order.kind} carries text, partner or role")
                if order.kind == "start" and order.action not in (None, ENTRANCE):
                    problems.append(f"{at}: start action {order.action!r} (only '{ENTRANCE}', an entrance)")
                if labels is not None and order.target is not None and not labels.known(order.target):
                    problems.append(f"{at}: target '{order.target}' is not a scene label")
            if seated is not None and (_needs_feet(order, seated, (name, index) in beside)
                                       or order.kind in SEAT_KINDS) and not sits_up(order, seated):
                problems.append(f"{at}: {order.kind} while {_ING[seated.kind]} (stand first)")
            if order.kind == "start":
                if index:
                    problems.append(f"{at}: start is not the first order")
                if order.pose not in POSES:
                    problems.append(f"{at}: start has no pose (stand, sit or lie)")
                elif order.pose in SEAT_KINDS:
                    seated = Order(order.pose, order.target)
            elif order.kind in SEAT_KINDS:
                if not sits_up(order, seated) and (
                        order.target is None or previous is None or not _walks_to(previous, order.target)):
                    problems.append(f"{at}: {order.kind} must follow a walk to its target")
                seated = order
            elif order.kind == "stand":
                if seated is None or seated.target != order.target:
                    problems.append(f"{at}: stand must follow sit or lie on the same target")
                seated = None
            elif _collapsed(order) is not None:
                seated = _collapsed(order)
            elif order.kind == "interact":
                seated = None if _gets_up(order) else seated
                problem = _text_problem(order.text, names, labels)
                if problem:
                    problems.append(f"{at}: {problem}")
                if order.partner not in orderset.characters or order.partner == name:
                    problems.append(f"{at}: partner '{order.partner}' is not another character")
                if order.role is not None and order.role not in ROLES:
                    problems.append(f"{at}: role '{order.role}' is not one of {', '.join(ROLES)}")
            for other, other_index in (*order.after, *order.together):
                if other not in orderset.characters or not 0 <= other_index < len(orderset.characters[other]):
                    problems.append(f"{at}: timing names no order {other}/{other_index}")
    for first, second in combinations(names, 2):
        mine = [o.text for o in orderset.characters[first] if o.kind == "interact" and o.partner == second]
        theirs = [o.text for o in orderset.characters[second] if o.kind == "interact" and o.partner == first]
        if mine != theirs:
            problems.append(f"{first}/{second}: interactions differ in count, order or text")
    if not problems:
        cycle = _playable(orderset.characters)
        if cycle:
            problems.append(cycle)
    return problems
