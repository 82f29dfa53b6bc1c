"""Key-action checks of a plot's orders (issue 13): does the orders JSON say what the plot says?

A check set (``crafter-plot-checks/1``, ``tests/plot/heldout/README.md``) lists, per plot, the key
actions a careful reader expects, each naming one character (``who``): who does what to whom,
where each starts, stays and leaves, in what order places are visited, what is reported as an
action the library lacks, and which order waits for which. This module answers those checks on
an orders document (``crafter-stage orders --json``, ``pipeline.plot.module.orders_for_scene``);
it knows nothing of the parser that made the document. A key the document lacks fails the check.
"""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

FORMAT = "crafter-plot-checks/1"
POSTURES = ("sit", "lie")
# The check keys that name the kind of check; the first one present wins.
BASE_KEYS = ("does", "starts", "stays", "visits", "goes", "leaves", "unknown")
TIMING_KEYS = ("after", "while")
# Walking-speed words, on a walk or leave check: the order's pace relative to an ordinary walk.
PACES = {"fast": lambda pace: pace is not None and pace > 1.0,
         "slow": lambda pace: pace is not None and pace < 1.0,
         "ordinary": lambda pace: pace is None or pace == 1.0}
KNOWN_KEYS = {"who", "to", "with", "on", "pose", "whole_shot", "pace", *BASE_KEYS, *TIMING_KEYS}

Node = tuple[str, int]  # (character, order index)


def load_checks(path: Path) -> list[dict]:
    """Return the plots of a check-set file, each checked for a well-formed spec.

    Parameters
    ----------
    path : Path
        A ``crafter-plot-checks/1`` JSON file.

    Returns
    -------
    list of dict
        ``{id, scene, cast, plot, checks}`` per plot.

    Raises
    ------
    ValueError
        The file is not in the format, or a check is malformed (naming the plot id).
    """
    document = json.loads(Path(path).read_text(encoding="utf-8"))
    if document.get("format") != FORMAT:
        raise ValueError(f"{path}: format is {document.get('format')!r}, expected {FORMAT!r}")
    for case in document["plots"]:
        for check in case["checks"]:
            problem = check_problem(check)
            if problem:
                raise ValueError(f"{path}: plot {case['id']}: {problem}: {json.dumps(check)}")
    return document["plots"]


def check_problem(check: dict, inner: bool = False) -> str | None:
    """Return why a check spec is malformed, or None when it is well formed."""
    if "who" not in check:
        return "no 'who'"
    unknown = sorted(set(check) - KNOWN_KEYS)
    if unknown:
        return f"unknown key {unknown[0]!r} (known: {', '.join(sorted(KNOWN_KEYS))})"
    base = [key for key in BASE_KEYS if key in check]
    if len(base) != 1:
        return f"needs exactly one of {', '.join(BASE_KEYS)}"
    if "to" in check and "with" in check:
        return "'to' and 'with' together"
    if "pace" in check and (base[0] not in ("goes", "leaves") or check["pace"] not in PACES):
        return f"'pace' must be one of {', '.join(PACES)}, on a 'goes' or 'leaves' check"
    timing = [key for key in TIMING_KEYS if key in check]
    if timing and (inner or base[0] in ("starts", "visits")):
        return f"'{timing[0]}' on a check that names no single order"
    for key in timing:
        problem = check_problem(check[key], inner=True)
        if problem:
            return f"inner check: {problem}"
    return None


def check_type(check: dict) -> str:
    """Return the name a check is reported under (``to``, ``with``, ``sit``, ``act``, ``after``, ``pace``, ...)."""
    for key in TIMING_KEYS:
        if key in check:
            return key
    if "pace" in check:
        return "pace"
    base = next(key for key in BASE_KEYS if key in check)
    if base != "does":
        return base
    if "to" in check:
        return "to"
    if "with" in check:
        return "with"
    if check["does"] in POSTURES or check["does"] == "stand":
        return check["does"]
    return "act"


def _rows(document: dict, name: str) -> list[dict]:
    return document.get("characters", {}).get(name, [])


def _links(row: dict, key: str) -> list[Node]:
    return [(str(character), int(index)) for character, index in row.get(key) or ()]


def _last_target(rows: list[dict], index: int) -> str | None:
    """Return where a character is at order ``index``: its target, else the latest one before."""
    for row in reversed(rows[:index + 1]):
        if row.get("target") is not None:
            return row["target"]
    return None


def _paced(row: dict, check: dict) -> bool:
    """Return whether a walk/leave row has the check's pace (no ``pace`` in the check: any)."""
    if "pace" not in check:
        return True
    return "pace" in row and PACES[check["pace"]](row["pace"])


def _interacts(rows: list[dict], action: str, partner: str, role: str | None = None) -> list[int]:
    return [i for i, row in enumerate(rows)
            if row.get("kind") == "interact" and row.get("action") == action and row.get("partner") == partner
            and (role is None or row.get("role") == role)]


def matching_orders(check: dict, document: dict) -> list[Node]:
    """Return the orders of ``check['who']`` that satisfy the check, timing aside.

    Parameters
    ----------
    check : dict
        One check (``tests/plot/heldout/README.md``).
    document : dict
        An orders document: ``{"characters": {name: [row, ...]}}``, rows with the contract's keys.

    Returns
    -------
    list of (str, int)
        (character, order index) of each order the check holds on; for ``visits`` the first
        order of the character when the places are visited in order; empty when it fails.
    """
    who = check["who"]
    rows = _rows(document, who)
    if "does" in check:
        action = check["does"]
        if "to" in check:
            other = check["to"]
            if not _interacts(_rows(document, other), action, who, "receiver"):
                return []
            return [(who, i) for i in _interacts(rows, action, other, "actor")]
        if "with" in check:
            other = check["with"]
            if not _interacts(_rows(document, other), action, who):
                return []
            return [(who, i) for i in _interacts(rows, action, other)]
        if action in POSTURES:
            place = check["on"]
            found = []
            for i, row in enumerate(rows):
                before = rows[i - 1] if i else {}
                on_place = row.get("target") == place or (
                    row.get("target") is None and before.get("kind") == "walk" and before.get("target") == place)
                if (row.get("kind") == action and on_place) or (
                        i == 0 and row.get("kind") == "start" and row.get("target") == place
                        and row.get("pose") == action):
                    found.append((who, i))
            return found
        if action == "stand":
            return [(who, i) for i, row in enumerate(rows) if row.get("kind") == "stand"]
        return [(who, i) for i, row in enumerate(rows) if row.get("kind") == "act" and row.get("action") == action]
    if "starts" in check:
        first = rows[0] if rows else {}
        pose = check.get("pose")
        held = (first.get("kind") == "start" and first.get("target") == check["starts"]
                and (pose is None or first.get("pose") == pose))
        return [(who, 0)] if held else []
    if "stays" in check:
        return [(who, i) for i, row in enumerate(rows)
                if row.get("kind") == "stay" and _last_target(rows, i) == check["stays"]
                and (not check.get("whole_shot") or row.get("hold") is True)]
    if "visits" in check:
        places = []
        for row in rows:
            target = row.get("target")
            if target is not None and (not places or places[-1] != target):
                places.append(target)
        wanted = iter(places)
        return [(who, 0)] if all(place in wanted for place in check["visits"]) else []
    if "goes" in check:
        return [(who, i) for i, row in enumerate(rows)
                if row.get("kind") == "walk" and row.get("target") == check["goes"] and _paced(row, check)]
    if "leaves" in check:
        return [(who, i) for i, row in enumerate(rows)
                if row.get("kind") == "leave" and row.get("target") == check["leaves"] and _paced(row, check)
                and all(later.get("kind") == "stay" for later in rows[i + 1:])]
    word = check["unknown"].lower()
    return [(who, i) for i, row in enumerate(rows)
            if row.get("kind") in ("act", "interact") and "action" in row and row["action"] is None
            and word in (row.get("text") or "").lower()]


def _together_class(document: dict, node: Node) -> set[Node]:
    """Return the orders that start with ``node`` (``together`` links either way, transitively)."""
    linked: dict[Node, set[Node]] = {}
    for name, rows in document.get("characters", {}).items():
        for index, row in enumerate(rows):
            for other in _links(row, "together"):
                linked.setdefault((name, index), set()).add(other)
                linked.setdefault(other, set()).add((name, index))
    found, frontier = {node}, [node]
    while frontier:
        for other in linked.get(frontier.pop(), ()):
            if other not in found:
                found.add(other)
                frontier.append(other)
    return found


def interaction_partner(document: dict, node: Node) -> Node | None:
    """Return the partner's side of an interact order (the k-th between the two), or None.

    The two sides of one interaction are one clip: they start and end together.
    """
    name, index = node
    rows = _rows(document, name)
    row = rows[index] if 0 <= index < len(rows) else {}
    partner = row.get("partner")
    if row.get("kind") != "interact" or not partner:
        return None
    mine = [i for i, r in enumerate(rows) if r.get("kind") == "interact" and r.get("partner") == partner]
    theirs = [i for i, r in enumerate(_rows(document, partner))
              if r.get("kind") == "interact" and r.get("partner") == name]
    rank = mine.index(index)
    return (partner, theirs[rank]) if rank < len(theirs) else None


def ends_before(document: dict, node: Node) -> set[Node]:
    """Return every order that ends before ``node`` starts, as the orders' links say.

    An order starts after its character's previous order and after its ``after`` links end;
    ``together`` links share a start, so they share those predecessors; an interaction's two
    sides end together, so an order after one side is after the other. Transitive.

    Parameters
    ----------
    document : dict
        Orders document (rows may lack ``after``/``together``: no links then).
    node : (str, int)
        (character, order index).

    Returns
    -------
    set of (str, int)
    """
    def direct(of: Node) -> set[Node]:
        found = set()
        for name, index in _together_class(document, of):
            rows = _rows(document, name)
            if index > 0:
                found.add((name, index - 1))
            if 0 <= index < len(rows):
                found.update(_links(rows[index], "after"))
        return found

    reached, frontier = set(), list(direct(node))
    while frontier:
        current = frontier.pop()
        if current not in reached:
            reached.add(current)
            frontier.extend(direct(current))
            other_side = interaction_partner(document, current)
            if other_side is not None:
                frontier.append(other_side)
    return reached


def check_passes(check: dict, document: dict | None) -> bool:
    """Return whether an orders document holds one check (timing included).

    Parameters
    ----------
    check : dict
        One check of a check set.
    document : dict or None
        The orders document; None when the orders could not be made (every check fails).

    Returns
    -------
    bool
    """
    if document is None:
        return False
    candidates = matching_orders(check, document)
    if "after" in check:
        earlier = set(matching_orders(check["after"], document))
        return any(earlier & ends_before(document, node) for node in candidates)
    if "while" in check:
        others = set(matching_orders(check["while"], document))
        return any(others & (_together_class(document, node) - {node}) for node in candidates)
    return bool(candidates)


def score_case(case: dict, document: dict | None) -> list[dict]:
    """Return one result per check of a plot: ``{check, type, passed}``."""
    return [{"check": check, "type": check_type(check), "passed": check_passes(check, document)}
            for check in case["checks"]]


def summarise(results: list[dict]) -> dict:
    """Return pass counts over check results: overall and per check type.

    Parameters
    ----------
    results : list of dict
        ``score_case`` results, concatenated over plots.

    Returns
    -------
    dict
        ``{"passed", "total", "rate", "by_type": {type: {"passed", "total", "rate"}}}``
        (rate 0.0 when there is nothing to count).
    """
    def rate(passed: int, total: int) -> dict:
        return {"passed": passed, "total": total, "rate": passed / total if total else 0.0}

    totals = Counter(result["type"] for result in results)
    passed = Counter(result["type"] for result in results if result["passed"])
    overall = rate(sum(passed.values()), len(results))
    overall["by_type"] = {kind: rate(passed[kind], totals[kind]) for kind in sorted(totals)}
    return overall
