"""The order rules of paper Fig. 16, enforced in code, with upstream's safe repairs.

``validate_and_repair`` runs on every backend's output (parser, bracket file,
LLM); ``check_valid`` states the same rules as a predicate. Every change is
recorded as a ``Repair``; what cannot be repaired raises ``OrderError``.
"""

from __future__ import annotations

import re
from itertools import combinations

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels, normalise, require_label
from pipeline.plot.orders import KINDS, Order, OrderSet, Repair

SEAT_KINDS = ("sit", "lie")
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


def _clean_orders(name, orders, names, labels, repairs, use_embedding) -> list[Order]:
    """Return orders whose kinds, targets and texts obey the element rules."""
    cleaned: list[Order] = []
    for index, order in enumerate(orders):
        if order.kind not in KINDS:
            repairs.append(Repair(name, index, "unknown-kind", f"removed '{order.kind}': only {', '.join(KINDS)} are allowed"))
            continue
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
            cleaned.append(Order("interact", None, text, order.partner))
            continue
        if order.text is not None or order.partner is not None:
            repairs.append(Repair(name, index, "stray-fields", f"removed text/partner from a {order.kind} order"))
        cleaned.append(Order(order.kind, target))
    return cleaned


def _sequence(name: str, orders: list[Order], labels: SceneLabels, repairs: list[Repair]) -> list[Order]:
    """Return the orders with walks before seats, stands after seats, no stray stands."""
    out: list[Order] = []
    seated: Order | None = None
    for index, order in enumerate(orders):
        if order.kind in ("walk", "interact") and seated is not None:
            out.append(Order("stand", seated.target))
            repairs.append(Repair(name, index, "stand-after-seat", f"inserted stand: cannot {order.kind} while {seated.kind}ing"))
            seated = None
        if order.kind in ("walk", "interact"):
            out.append(order)
        elif order.kind == "stand":
            if seated is None:
                repairs.append(Repair(name, index, "stand-without-seat", "removed stand: the character was not sitting or lying"))
            else:
                out.append(Order("stand", seated.target))
                seated = None
        else:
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
            if seated is not None:
                if seated.kind == order.kind and seated.target == target:
                    repairs.append(Repair(name, index, "duplicate-seat", f"removed a second {order.kind} on '{target}'"))
                    continue
                out.append(Order("stand", seated.target))
                repairs.append(Repair(name, index, "stand-after-seat", f"inserted stand before {order.kind}ing again"))
                seated = None
            if not (out and out[-1] == Order("walk", target)):
                out.append(Order("walk", target))
                repairs.append(Repair(name, index, "walk-before-seat", f"inserted walk to '{target}' before {order.kind}"))
            seated = Order(order.kind, target)
            out.append(seated)
    first = next((i for i, order in enumerate(out) if order.kind == "interact"), None)
    if first is not None and first < 2:
        out[:0] = [Order("walk")] * (2 - first)
        repairs.append(Repair(name, 0, "walk-before-interact", f"inserted {2 - first} walk(s) to a random point before the first interaction"))
    if len(out) <= 1:
        repairs.append(Repair(name, 0, "pad-short-list", f"padded a list of {len(out)} order(s) with walks to random points"))
        out[:0] = [Order("walk")] * (3 - len(out))
    return out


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
            characters[name][index] = Order("interact", None, order.text, partner)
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
                characters[second][b] = Order("interact", None, text, first)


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


def validate_and_repair(orderset: OrderSet, labels: SceneLabels, use_embedding: bool = True) -> OrderSet:
    """Return orders that obey every rule of Fig. 16, repairing what is safe.

    Parameters
    ----------
    orderset : OrderSet
        Any backend's orders.
    labels : SceneLabels
        The scene's labels; unknown targets map to a label meaning the same.
    use_embedding : bool
        Allow sentence-embedding similarity for targets the lexicon does not know.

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
    characters = {
        name: _sequence(name, _clean_orders(name, orders, names, labels, repairs, use_embedding), labels, repairs)
        for name, orders in orderset.characters.items()
    }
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
    result = OrderSet(characters, repairs, orderset.plot, dict(orderset.genders))
    problems = check_valid(result, labels)
    if problems:
        raise OrderError(f"orders still break the rules after repair: {problems[0]}", where="orders")
    return result


def check_valid(orderset: OrderSet, labels: SceneLabels | None = None) -> list[str]:
    """Return every broken rule (empty when the orders are valid).

    Parameters
    ----------
    orderset : OrderSet
        Orders to check.
    labels : SceneLabels, optional
        When given, targets must be labels of this scene.

    Returns
    -------
    list of str
        One line per broken rule, naming character and index.
    """
    problems: list[str] = []
    names = list(orderset.characters)
    if not names:
        problems.append("no characters")
    for name, orders in orderset.characters.items():
        if len(orders) < 2:
            problems.append(f"{name}: fewer than two orders")
        first = next((i for i, order in enumerate(orders) if order.kind == "interact"), None)
        if first is not None and first < 2:
            problems.append(f"{name}/{first}: an interaction needs two orders before it")
        for index, order in enumerate(orders):
            at = f"{name}/{index}"
            previous = orders[index - 1] if index else None
            if order.kind not in KINDS:
                problems.append(f"{at}: unknown kind '{order.kind}'")
                continue
            if order.kind != "interact":
                if order.text is not None or order.partner is not None:
                    problems.append(f"{at}: {order.kind} carries text or partner")
                if labels is not None and order.target is not None and order.target not in labels.instances:
                    problems.append(f"{at}: target '{order.target}' is not a scene label")
            if previous is not None and previous.kind in SEAT_KINDS and order.kind != "stand":
                problems.append(f"{at}: {order.kind} while {previous.kind}ing (stand first)")
            if order.kind in SEAT_KINDS:
                if order.target is None or previous is None or previous != Order("walk", order.target):
                    problems.append(f"{at}: {order.kind} must follow a walk to its target")
            elif order.kind == "stand":
                if previous is None or previous.kind not in SEAT_KINDS or previous.target != order.target:
                    problems.append(f"{at}: stand must follow sit or lie on the same target")
            elif order.kind == "interact":
                problem = _text_problem(order.text, names, labels)
                if problem:
                    problems.append(f"{at}: {problem}")
                if order.partner not in orderset.characters or order.partner == name:
                    problems.append(f"{at}: partner '{order.partner}' is not another character")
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
