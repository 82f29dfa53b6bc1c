"""Plot fidelity benchmark (issue 13): key actions on the held-out and development sets, and on built shots.

    .venv/bin/python bench/fidelity.py                  # the three sets side by side, then the built shots
    .venv/bin/python bench/fidelity.py --no-built       # orders only (about a second per plot set)
    .venv/bin/python bench/fidelity.py --set dev --misses   # what a development set misses
    .venv/bin/python bench/fidelity.py --json
    .venv/bin/python bench/fidelity.py --set stage [--ids s01,s02] [--keep DIR]   # the staging probes only
    .venv/bin/python bench/fidelity.py --set stage_heldout   # the held-out built probes (totals only)

Sets: ``heldout3`` (``tests/plot/heldout3/plots.json``, FROZEN in session 10) and ``heldout2``
(``tests/plot/heldout2/plots.json``, FROZEN in session 3), each written before any parser change of its
session was read and before the parser was run on it, are the **held-out gates** (``GATES``). ``heldout`` (v1,
``tests/plot/heldout/plots.json``, frozen in session 2) has been a **development set** since v2
landed: its file stays frozen, but its misses may be read and tuned against. ``dev``
(``tests/plot/dev/plots.json``) is the development set the rules were written on.
``dev_stranger_s11`` (session 11) was written by a stranger to the rules, before the parser ran on
it. The development sets are reported beside the gates. ``fresh_s11`` (``UNSEEN``, FROZEN in session
11) is an unseen batch in the same styles: not a gate, but its misses are hidden like a gate's.

Orders part: every plot of each set goes through ``pipeline.plot.module.orders_for_scene`` (the ``crafter-stage orders --json``
document); its key-action checks are scored by ``pipeline.plot.fidelity`` (format and check
meanings: ``tests/plot/heldout/README.md``). Printed per set: checks passed (a check names its
actor, so this is "key actions right with the right actor"), the pass rate per check type, the
share of valid orders (made without error, and ``check_valid`` finds nothing), and the median and
largest ``orders_for_scene`` time per plot after load: a first pass over the set loads the parser
and what it loads lazily (the embedding model), the second pass is timed and scored, and each
preset room is built once (``orders_for_scene`` rebuilds its preset on every call, about
0.5 s, which is scene loading, not orders; the bench keeps one room per preset in memory).

Built part (``--built``, on by default): a handful of plots of each set (``BUILT_IDS``: fifteen
of v2, eleven of v1, and the issue's own examples from the development set) are built into real shots
(``crafter-stage new`` + ``build`` in a temporary folder) and their checks are asked of the
**composed stage** through ``pipeline.metrics.fidelity``: the actor's hand (foot, head) reaches
the receiver and not the reverse, or (wave, bow, help up) the actor makes the gesture and not the
receiver; both sides of a hug, handshake, high five, held hands or mutual kiss reach each other;
the interaction played is the one written; an entrance starts within 1.2 m of the door,
an opening pose is held at frame 0 on its place; "the whole time" never leaves 1.2 m of the place,
nor a stay order while it lasts; a walk ends by its place, at its pace (rushes: faster than the
ordinary walk, tiptoes: slower); places are visited in order; a leaver ends by the door or
hidden; a sitter (lier) sits (lies) on the place and walks at most 2 m beyond the straight line
(from where the way to the seat begins), and sits (lies) down within 3.5 s of stopping there
(``sit_delay``: no second walk along the seat, no long turn on the spot),
one who gets up stands; an unknown action is not replaced by a library clip; a reply (an
action ``after`` another) starts after what it answers, in the orders and on the bodies
(its contact, gesture or sign is made only after the answered one's is over); a "while" pair plays at
the same time (overlapping for at least half of the shorter), in the orders and on the bodies (the
frames each is seen done); a single-person act
shows its sign (a clap's hands meet more than once, a kneel's knee reaches the floor, a cup is
put down on the table it was told; acts without a sign, such as nod, are scored on the orders
only); every character's motion is free of jump cuts.

Staging probes (``--set stage``, also in ``all``): ``tests/fidelity_stage/plots.json``
(``crafter-stage-checks/1``, its README), plots in the issue's style written before the staging
fixes of session 5, all built and asked only of the composed stage: the plot checks above plus
who walks up to whom (``reaches``), where each ends (``ends``), whether one who "stands by the
door" is seen at frame 0 (``visible``), whether an act "at" someone or something faces it
(``at``) and whether one who hands something over from a seat stays seated through it (``seated``).

Held-out built probes (``--set stage_heldout``, not in ``all``): ``tests/fidelity_heldout/plots.json``
(FROZEN in session 10, its README), asked like the staging probes; their failures are never printed.

The misses of the gates and of the ``UNSEEN`` sets are never printed, nor their built-shot failures
(nobody may tune against them: only per-type totals); ``--misses`` lists the development sets'. Exit status 1 unless: on each
held-out gate key actions >= 95 % and valid orders 100 %, median orders time <= 50 ms per plot on every
set, and (with ``--built``) every built-shot check passes.
"""
from __future__ import annotations

import argparse
import contextlib
import functools
import json
import os
import statistics
import sys
import tempfile
import time
from dataclasses import fields
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.scenarios.goals import finish  # noqa: E402
from pipeline.plot.fidelity import check_problem, check_type, load_checks, matching_orders, score_case, summarise  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SETS = {"heldout3": ROOT / "tests" / "plot" / "heldout3" / "plots.json",
        "heldout2": ROOT / "tests" / "plot" / "heldout2" / "plots.json",
        "heldout": ROOT / "tests" / "plot" / "heldout" / "plots.json",
        "dev": ROOT / "tests" / "plot" / "dev" / "plots.json",
        # Session 11, helper scribe: plots written by a stranger to the rules (a development set: fixers tune on it).
        "dev_stranger_s11": ROOT / "tests" / "plot" / "dev_stranger_s11" / "plots.json",
        # Session 11, helper scribe: an unseen batch in the same styles (FROZEN; only scribe and the lead read it).
        "fresh_s11": ROOT / "tests" / "plot" / "fresh_s11" / "plots.json"}
#: The held-out gates (v3 written in session 10, v2 in session 3): each must reach KEY_ACTIONS_MIN with
#: every plot's orders valid, and their misses are never printed; the other sets are development sets
#: reported beside them.
GATES = ("heldout3", "heldout2")
#: Unseen sets that are not gates: scored and reported like a gate (totals per type), misses never printed.
UNSEEN = ("fresh_s11",)
#: Column headings of the printed tables.
LABELS = {"heldout3": "v3 held-out (gate)", "heldout2": "v2 held-out (gate)", "heldout": "v1 (now dev)",
          "dev": "dev", "dev_stranger_s11": "dev stranger s11", "fresh_s11": "fresh s11 (unseen)",
          "stage": "stage probes",
          "stage_heldout": "held-out probes"}
#: Plots built in the built part. v2: one-way interactions in several wordings (a slap then a fast
#: exit, a passive push, a kick, a kiss, a pat, a passive hand-over), an entrance and a handshake
#: after getting up, staying by the window the whole time, two sitters, an unknown action, a
#: rush, an opening lie, an elided visit order, two pairs of single-person acts; all three
#: presets. v1: one-way interactions (slap, kick, kiss, punch then a push back), a symmetric hug
#: after an entrance, an unknown action, opening poses, staying by the window the whole time, two
#: sitters, an exit; all three presets. Development: the issue's own examples (d01 "Jack slaps
#: Amy." has the actor second in name order; d08 is the demo plot).
BUILT_IDS = {"heldout3": ("x01", "x14", "x34", "x81", "x106"),
             "heldout2": ("v02", "v03", "v04", "v05", "v11", "v16", "v35", "v40", "v52", "v55", "v68", "v74",
                         "v84", "v88", "v95"),
             "heldout": ("h01", "h02", "h03", "h04", "h07", "h08", "h09", "h10", "h11", "h25", "h31"),
             "dev": ("d01", "d03", "d04", "d05", "d06", "d07", "d08"),
             "dev_stranger_s11": (), "fresh_s11": ()}
#: Built-shot staging probes (``crafter-stage-checks/1``, ``tests/fidelity_stage/README.md``): every
#: plot is built and asked only of the composed stage (no orders part).
STAGE = "stage"
STAGE_SET = ROOT / "tests" / "fidelity_stage" / "plots.json"
STAGE_FORMAT = "crafter-stage-checks/1"
#: Held-out built probes (``tests/fidelity_heldout/README.md``, FROZEN in session 10): built only, like
#: ``stage``, only with ``--set stage_heldout``; their failures are never printed (totals per type only).
STAGE_HELDOUT = "stage_heldout"
STAGE_HELDOUT_SET = ROOT / "tests" / "fidelity_heldout" / "plots.json"
#: The sets whose misses and built-shot failures are never printed.
HIDDEN = (*GATES, *UNSEEN, STAGE_HELDOUT)
#: Keys of the stage set beyond the plot checks': bases ``reaches`` (walks up to that character)
#: and ``ends`` (at that place, or hidden, at the last frame); on a ``starts`` check ``visible``
#: (seen at frame 0, standing in the room), on a single-person act ``at`` (faces that character or place),
#: on an interaction ``seated`` (the one named sits through the whole interaction: "Mia, on the sofa,
#: hands Ben a cup" does not get up to hand it), and on a sit or lie ``seated`` (never standing from the
#: first frame until it is done: "Lena, lying on the bed, sits up" sits up where she lies).
STAGE_BASES = ("reaches", "ends")
STAGE_EXTRAS = ("visible", "at", "seated")
KEY_ACTIONS_MIN = 0.95
ORDERS_MS_MAX = 50.0


def _order_set(document: dict):
    """Return the OrderSet of an orders document (rows keep the keys ``Order`` has)."""
    from pipeline.plot.orders import Order, OrderSet

    names = {field.name for field in fields(Order)}

    def order(row: dict) -> Order:
        values = {key: row[key] for key in names if key in row}
        for key in ("after", "together"):
            if key in values:
                values[key] = tuple(tuple(link) for link in values[key] or ())
        return Order(**values)

    return OrderSet({name: [order(row) for row in rows] for name, rows in document["characters"].items()},
                    plot=document.get("plot", ""), genders=document.get("genders", {}))


def _stage_problem(check: dict) -> str | None:
    """Return why a stage-set check is malformed, or None (plot checks as ``check_problem`` says)."""
    bases = [key for key in STAGE_BASES if key in check]
    if bases:
        extra = sorted(set(check) - {"who", bases[0]})
        return f"'{bases[0]}' takes only 'who' (got {', '.join(extra)})" if extra else None
    if "visible" in check and "starts" not in check:
        return "'visible' only on a 'starts' check"
    if "at" in check and ("does" not in check or {"to", "with", "on"} & set(check)):
        return "'at' only on a single-person act check ('does' without 'to', 'with' or 'on')"
    if "seated" in check and not ({"to", "with"} & set(check) or check.get("does") in ("sit", "lie")):
        return "'seated' only on an interaction check ('does' with 'to' or 'with') or a sit or lie"
    return check_problem(_plain(check))


def _plain(check: dict) -> dict:
    """Return a stage-set check without its stage-only extras (a plot check)."""
    return {key: value for key, value in check.items() if key not in STAGE_EXTRAS}


def _type(check: dict) -> str:
    """Return the type a stage-set or plot check is reported under."""
    return next((key for key in STAGE_BASES if key in check), None) or check_type(_plain(check))


def load_stage_checks(path: Path = STAGE_SET) -> list[dict]:
    """Return the plots of a ``crafter-stage-checks/1`` file, each check well formed.

    Raises
    ------
    ValueError
        The file is not in the format, or checks are malformed (each named with its plot id).
    """
    document = json.loads(Path(path).read_text(encoding="utf-8"))
    if document.get("format") != STAGE_FORMAT:
        raise ValueError(f"{path}: format is {document.get('format')!r}, expected {STAGE_FORMAT!r}")
    problems = [f"plot {case['id']}: {problem}: {json.dumps(check)}" for case in document["plots"]
                for check in case["checks"] if (problem := _stage_problem(check))]
    if problems:
        raise ValueError(f"{path}: " + "; ".join(problems))
    return document["plots"]


def score_set(cases: list[dict]) -> dict:
    """Return the orders part's numbers for one set.

    Returns
    -------
    dict
        ``summarise`` output plus ``plots``, ``valid`` (count), ``valid_rate``, ``ms_median``,
        ``ms_max`` and ``misses`` (plot id, plot, check, the character's rows or the error).
    """
    from pipeline.plot.module import orders_for_scene, scene_labels
    from pipeline.plot.validate import check_valid
    from pipeline.scene import presets

    if not hasattr(presets.build_preset, "cache_info"):
        presets.build_preset = functools.lru_cache(maxsize=None)(presets.build_preset)
    build_preset = presets.build_preset
    labels = {scene: scene_labels(build_preset(scene).objects) for scene in {case["scene"] for case in cases}}
    for case in cases:  # load pass: the parser, and whatever it loads lazily (embeddings)
        try:
            orders_for_scene(case["scene"], case["plot"], case["cast"])
        except Exception:  # noqa: BLE001 - reported by the timed pass below
            pass
    results, valid, seconds, misses = [], 0, [], []
    for case in cases:
        start = time.perf_counter()
        try:
            document, failure = orders_for_scene(case["scene"], case["plot"], case["cast"]), None
        except Exception as error:  # noqa: BLE001 - a parser crash is an invalid result, reported
            document, failure = None, f"{type(error).__name__}: {error}"
        seconds.append(time.perf_counter() - start)
        if document is not None:
            problems = check_valid(_order_set(document), labels[case["scene"]])
            valid += not problems
            failure = "; ".join(problems) or None
        for result in score_case(case, document):
            results.append(result)
            if not result["passed"]:
                who = result["check"]["who"]
                misses.append({"id": case["id"], "plot": case["plot"], "check": result["check"],
                               "orders": document["characters"].get(who) if document else None,
                               "problem": failure})
    summary = summarise(results)
    summary.update(plots=len(cases), valid=valid, valid_rate=valid / len(cases),
                   ms_median=1000 * statistics.median(seconds), ms_max=1000 * max(seconds),
                   load_average=round(os.getloadavg()[0], 2), cpus=os.cpu_count(), misses=misses)
    return summary


def _interact_index(shot, actor: str, receiver: str, action: str, one_way: bool) -> int | None:
    """Return the actor's interact order with the receiver that the stage is asked about.

    The one the check matches when the orders carry roles and actions (``one_way``: the actor's
    side, role ``actor``, as in "Greta waves back at Felipe" after his wave to her); otherwise
    the one whose played interaction is ``action``, else the first with that partner: the motion
    is measured even when the orders are wrong.
    """
    from pipeline.metrics.fidelity import played_interaction

    matched = matching_orders({"who": actor, "does": action, "to" if one_way else "with": receiver}, shot.orders)
    if matched:
        return matched[0][1]
    rows = shot.orders["characters"].get(actor, [])
    candidates = [i for i, row in enumerate(rows) if row["kind"] == "interact" and row["partner"] == receiver
                  and not (one_way and row.get("role") == "receiver")]
    played = [i for i in candidates if played_interaction(shot, actor, i) == action]
    return (played or candidates or [None])[0]


def _approach_start(rows: list[dict], index: int) -> float:
    """Return the frame the way to a seat starts: the sit/lie order's own start, or that of the
    walks to the same place just before it (what went before, a visit elsewhere, is not detour)."""
    first = index
    place = rows[index].get("target")
    while first > 0 and rows[first - 1]["kind"] == "walk" and rows[first - 1].get("target") == place:
        first -= 1
    if first == index and index > 0 and rows[index - 1]["kind"] == "start":
        first = index - 1
    return rows[first]["startFrame"]


def _order_index(check: dict, document: dict, kind: str, place: str | None) -> int | None:
    """Return the order a walk/leave/stay check is asked of on the stage: the one the check matches,
    else the character's first ``kind`` order to ``place`` (any pace; ``place`` None: any; a walk:
    also an act that walks there, ``generators.WALKING_ACTS``: 'tiptoes over to the wardrobe'), else None."""
    matched = matching_orders(check, document)
    if matched:
        return matched[0][1]
    from pipeline.motion.generators import WALKING_ACTS

    rows = document["characters"].get(check["who"], [])
    walks = (lambda row: row["kind"] == "act" and row.get("action") in WALKING_ACTS) if kind == "walk" else None
    return next((i for i, row in enumerate(rows) if (row["kind"] == kind or walks and walks(row))
                 and place in (None, row.get("target"))), None)


def _reply_finding(shot, check: dict, index: int) -> list[tuple[str, object]]:
    """Return the timing findings of a check whose own order is ``index``: with ``after``, it starts
    on the stage after the order its inner check names has ended, and where both actions are
    measured on the bodies it is made only after the other is done; with ``while``, the two orders
    play at the same time, and (both measured) are seen done together (none without either)."""
    from pipeline.metrics import fidelity as stage
    from pipeline.metrics.fidelity import Finding

    if "while" in check:
        matched = matching_orders(check["while"], shot.orders)
        if not matched:
            return [("while", Finding(False, None, f"no order for {json.dumps(check['while'])} to play beside"))]
        other, other_index = matched[0]
        found = [("while", stage.overlaps(shot, check["who"], index, other, other_index))]
        does, other_does = check.get("does"), check["while"].get("does")
        if does and other_does and stage.measures_acting(does) and stage.measures_acting(other_does):
            found.append(("while_on_screen", stage.overlaps_on_screen(shot, check["who"], index, does, other,
                                                                      other_index, other_does)))
        return found
    if "after" not in check:
        return []
    inner = check["after"]
    if "to" in inner or "with" in inner:
        earlier = _interact_index(shot, inner["who"], inner.get("to", inner.get("with")), inner["does"], "to" in inner)
    else:
        matched = matching_orders(inner, shot.orders)
        earlier = matched[0][1] if matched else None
    if earlier is None:
        return [("after", Finding(False, None, f"no order of {inner['who']} for {json.dumps(inner)} to wait for"))]
    found = [("after", stage.starts_after(shot, check["who"], index, inner["who"], earlier))]
    if "does" in check and "does" in inner and stage.measures_acting(check["does"]) \
            and stage.measures_acting(inner["does"]):
        found.append(("after_on_screen", stage.answers_on_screen(shot, check["who"], index, check["does"],
                                                                 inner["who"], earlier, inner["does"])))
    return found


def _faces_finding(shot, check: dict):
    """Return whether the act a check names is done facing its ``at`` (a character or a place): the
    order the check matches, else the character's first act order with that action."""
    from pipeline.metrics import fidelity as stage
    from pipeline.metrics.fidelity import Finding

    matched = matching_orders(_plain(check), shot.orders)
    rows = shot.orders["characters"][check["who"]]
    index = matched[0][1] if matched else next(
        (i for i, row in enumerate(rows) if row["kind"] == "act" and row.get("action") == check["does"]), None)
    if index is None:
        return Finding(False, None, f"no {check['does']} act order of {check['who']}")
    return stage.faces_during(shot, check["who"], index, check["at"])


def stage_findings(case: dict, shot) -> list[tuple[str, object]]:
    """Return ``(check type, Finding)`` for each of a plot's checks that a composed stage can answer."""
    from pipeline.metrics import fidelity as stage
    from pipeline.metrics.fidelity import Finding

    document = shot.orders
    found = []
    for check in case["checks"]:
        who = check["who"]
        if who not in shot.bodies:
            found.append((_type(check), Finding(False, None, f"{who} is not in the built shot")))
            continue
        if "reaches" in check:
            other = check["reaches"]
            found.append(("reaches", stage.reaches_person(shot, who, other) if other in shot.bodies
                          else Finding(False, None, f"{other} is not in the built shot")))
            continue
        if "ends" in check:
            found.append(("ends", stage.ends_at(shot, who, check["ends"])))
            continue
        if check.get("visible"):
            found.append(("visible", stage.seen_at_start(shot, who)))
        if "at" in check:
            found.append(("faces", _faces_finding(shot, check)))
        seated = bool(check.get("seated"))
        check = _plain(check)
        if "starts" in check:
            found.append(("starts", stage.starts_at(shot, who, check["starts"])))
            if check.get("pose"):
                found.append(("posture", stage.in_pose(shot, who, float(shot.frames[who][0]), check["pose"],
                                                       check["starts"])))
        elif "stays" in check and check.get("whole_shot"):
            found.append(("stays", stage.stays_at(shot, who, check["stays"])))
        elif "stays" in check:
            index = _order_index(check, document, "stay", None)
            if index is None:
                found.append(("stays", Finding(False, None, f"{who} has no stay order")))
                continue
            found.append(("stays", stage.stays_during(shot, who, index, check["stays"])))
            found.extend(_reply_finding(shot, check, index))
        elif "visits" in check:
            found.append(("visits", stage.visits_in_order(shot, who, check["visits"])))
        elif "goes" in check or "leaves" in check:
            kind, place = ("walk", check["goes"]) if "goes" in check else ("leave", check["leaves"])
            index = _order_index(check, document, kind, place)
            if index is None:
                found.append((check_type(check), Finding(False, None, f"{who} has no {kind} order to {place}")))
                continue
            found.append(("goes", stage.arrives_at(shot, who, index, place)) if kind == "walk"
                         else ("leaves", stage.ends_at(shot, who, place)))
            if "pace" in check:
                found.append(("pace", stage.paced(shot, who, index, check["pace"])))
            found.extend(_reply_finding(shot, check, index))
        elif "unknown" in check:
            matched = matching_orders(check, document)
            rows = document["characters"][who]
            index = matched[0][1] if matched else next(
                (i for i, row in enumerate(rows) if check["unknown"] in (row.get("text") or "").lower()), None)
            if index is None:
                found.append(("unknown", Finding(False, None, f"no order of {who} keeps '{check['unknown']}'")))
            else:
                played = stage.played_interaction(shot, who, index)
                found.append(("unknown", Finding(played is None, played,
                                                 f"{who}/Order_{index:02d} keeps the writer's words; plays {played!r}")))
        elif check.get("does") in ("sit", "lie") and "on" in check:
            matched = [i for _, i in matching_orders(check, document)]
            if not matched:
                found.append(("sit_detour", Finding(False, None, f"no {check['does']} order of {who} on {check['on']}")))
            else:
                rows = document["characters"][who]
                end = rows[matched[0]]["endFrame"]
                found.append(("posture", stage.in_pose(shot, who, end, check["does"], check["on"], -stage.POSE_HOLD_S)))
                way_from = _approach_start(rows, matched[0])
                found.append(("sit_detour", stage.walk_detour(shot, who, end, from_frame=way_from)))
                found.append(("sit_delay", stage.sit_delay(shot, who, matched[0], way_from)))
                if seated:
                    found.append(("posture", stage.stays_down(shot, who, end)))
                found.extend(_reply_finding(shot, check, matched[0]))
        elif check.get("does") == "stand":
            matched = [i for _, i in matching_orders(check, document)]
            if not matched:
                found.append(("posture", Finding(False, None, f"no stand order of {who}")))
                continue
            found.append(("posture", stage.in_pose(shot, who, document["characters"][who][matched[0]]["endFrame"],
                                                   "stand", hold_s=-stage.POSE_HOLD_S)))
            found.extend(_reply_finding(shot, check, matched[0]))
        elif "to" not in check and "with" not in check and (check.get("does") in stage.ACT_SIGNS
                                                              or "while" in check or "after" in check):
            # An act without a sign on the bodies ('watches her') is still timed on the stage.
            matched = [i for _, i in matching_orders(check, document)]
            if not matched:
                found.append(("act", Finding(False, None, f"no {check['does']} act order of {who}")))
                continue
            if check["does"] in stage.ACT_SIGNS:
                found.append(("act", stage.acts_out(shot, who, matched[0], check["does"])))
            found.extend(_reply_finding(shot, check, matched[0]))
        elif "to" in check or "with" in check:
            other = check.get("to", check.get("with"))
            index = _interact_index(shot, who, other, check["does"], "to" in check)
            if index is None:
                found.append(("interaction", Finding(False, None, f"{who} has no interaction with {other}")))
                continue
            found.append(("interaction", stage.matched_interaction(shot, who, index, check["does"])))
            if seated:
                order = shot.order(who, index)
                span_s = (order["endFrame"] - order["startFrame"]) / shot.stage.GetTimeCodesPerSecond()
                found.append(("posture", stage.in_pose(shot, who, order["startFrame"], "sit", hold_s=span_s)))
            if "to" in check and check["does"] in stage.REACH:
                found.append(("reach", stage.reaches(shot, who, other, index, check["does"])))
            elif "to" in check and check["does"] in stage.GESTURES:
                found.append(("gesture", stage.gestures(shot, who, other, index, check["does"])))
            elif "with" in check and check["does"] in stage.MEET:
                found.append(("meet", stage.meets(shot, who, other, index, check["does"])))
            found.extend(_reply_finding(shot, check, index))
    found.extend(("continuity", stage.largest_step(shot, name)) for name in shot.bodies)
    return found


def built_part(cases: list[dict], workdir: Path) -> dict:
    """Build each case into a shot and answer its checks on the composed stage.

    Returns
    -------
    dict
        ``{"shots", "built", "passed", "total", "rate", "by_type": {type: {passed, total, rate}},
        "seconds", "failures": [one line per failed finding, by plot id]}``.
    """
    import io

    from pipeline.cli import main
    from pipeline.metrics.fidelity import Finding, read_shot

    results, failures, built = [], [], 0
    start = time.perf_counter()
    for case in cases:
        path = workdir / case["id"] / "shot.usda"
        argv = ["new", str(path), "--scene", case["scene"], "--plot", case["plot"]]
        if case["cast"]:
            argv += ["--cast", ",".join(f"{name}:{gender}" for name, gender in case["cast"].items())]
        log = io.StringIO()
        with contextlib.redirect_stderr(log), contextlib.redirect_stdout(log):
            code = main(argv) or main(["build", str(path)])
        if code:
            error = log.getvalue().strip().splitlines()[-1:] or ["(no message)"]
            findings = [(_type(check), Finding(False, None, f"build failed: {error[0]}"))
                        for check in case["checks"]]
        else:
            built += 1
            findings = stage_findings(case, read_shot(path))
        for kind, finding in findings:
            results.append({"type": kind, "passed": finding.passed})
            if not finding.passed:
                failures.append(f"{case['id']} {kind}: {finding.detail}")
    summary = summarise(results)
    summary.update(shots=len(cases), built=built, seconds=round(time.perf_counter() - start, 1), failures=failures)
    return summary


def _rate(entry: dict | None) -> str:
    return f"{100 * entry['rate']:5.1f}% ({entry['passed']}/{entry['total']})" if entry else "-"


def print_sets(scores: dict) -> None:
    names = list(scores)
    print(f"{'':22}" + "".join(f"{LABELS[name]:>22}" for name in names))
    print(f"{'plots':22}" + "".join(f"{scores[n]['plots']:>22}" for n in names))
    print(f"{'key actions (actor)':22}" + "".join(f"{_rate(scores[n]):>22}" for n in names))
    valid = {n: {"rate": scores[n]["valid_rate"], "passed": scores[n]["valid"], "total": scores[n]["plots"]}
             for n in names}
    print(f"{'valid orders':22}" + "".join(f"{_rate(valid[n]):>22}" for n in names))
    print(f"{'orders ms median/max':22}" + "".join(
        f"{scores[n]['ms_median']:>14.1f} / {scores[n]['ms_max']:5.1f}" for n in names))
    print(f"{'  (load avg / cpus)':22}" + "".join(f"{str(scores[n]['load_average']) + ' / ' + str(scores[n]['cpus']):>22}"
                                                  for n in names))
    types = sorted({t for n in names for t in scores[n]["by_type"]})
    for kind in types:
        print(f"{'  ' + kind:22}" + "".join(f"{_rate(scores[n]['by_type'].get(kind)):>22}" for n in names))


def print_built(built: dict, show_failures: bool) -> None:
    names = list(built)
    print("\nbuilt shots: checks on the composed stage")
    print(f"{'':22}" + "".join(f"{LABELS[name]:>22}" for name in names))
    print(f"{'shots built':22}" + "".join(f"{str(built[n]['built']) + '/' + str(built[n]['shots']):>22}"
                                           for n in names))
    print(f"{'stage checks':22}" + "".join(f"{_rate(built[n]):>22}" for n in names))
    for kind in sorted({t for n in names for t in built[n]["by_type"]}):
        print(f"{'  ' + kind:22}" + "".join(f"{_rate(built[n]['by_type'].get(kind)):>22}" for n in names))
    print(f"{'seconds':22}" + "".join(f"{built[n]['seconds']:>22}" for n in names))
    if show_failures:
        for name in (name for name in names if name not in HIDDEN):
            for line in built[name]["failures"]:
                print(f"  FAIL {line}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--set", choices=("all", *SETS, STAGE, STAGE_HELDOUT), default="all",
                        help=f"which plot set (default all; {STAGE!r}: the staging probes, {STAGE_HELDOUT!r}: the "
                             "held-out probes, both built only)")
    parser.add_argument("--built", action=argparse.BooleanOptionalAction, default=True,
                        help="also build shots (BUILT_IDS of each set) and check the composed stages (default on; minutes)")
    parser.add_argument("--ids", help="build only these plot ids (comma-separated), of the sets chosen")
    parser.add_argument("--keep", type=Path, help="build the shots in this folder and keep them (default: a temporary one)")
    parser.add_argument("--misses", action="store_true",
                        help="list the development sets' misses and built-shot failures (never the gates' or unseen sets')")
    parser.add_argument("--json", action="store_true", help="print one JSON document instead")
    args = parser.parse_args(argv)

    names = list(SETS) if args.set == "all" else [name for name in SETS if name == args.set]
    cases = {name: load_checks(SETS[name]) for name in names}
    scores = {name: score_set(cases[name]) for name in names}
    held_misses = [scores[name].pop("misses") for name in HIDDEN if name in scores] or None
    built = None
    if args.built or args.set in (STAGE, STAGE_HELDOUT):
        chosen = {name: [case for case in cases[name] if case["id"] in BUILT_IDS[name]] for name in names}
        if args.set in ("all", STAGE):
            chosen[STAGE] = load_stage_checks()
        if args.set == STAGE_HELDOUT:
            chosen[STAGE_HELDOUT] = load_stage_checks(STAGE_HELDOUT_SET)
        if args.ids:
            wanted = set(args.ids.split(","))
            chosen = {name: [case for case in plots if case["id"] in wanted] for name, plots in chosen.items()}
        with (contextlib.nullcontext(str(args.keep)) if args.keep
              else tempfile.TemporaryDirectory(prefix="crafter-fidelity-")) as workdir:
            built = {name: built_part(plots, Path(workdir) / name) for name, plots in chosen.items() if plots}

    problems, goals = [], {}
    for gate in (gate for gate in GATES if gate in scores):
        held = scores[gate]
        goals[f"{gate}_key_actions_ge_{100 * KEY_ACTIONS_MIN:.0f}pct"] = held["rate"] >= KEY_ACTIONS_MIN
        goals[f"{gate}_valid_orders_all"] = held["valid"] == held["plots"]
        if held["rate"] < KEY_ACTIONS_MIN:
            problems.append(f"held-out {gate} key actions {100 * held['rate']:.1f}% < {100 * KEY_ACTIONS_MIN:.0f}%")
        if held["valid"] < held["plots"]:
            problems.append(f"held-out {gate} valid orders {held['valid']}/{held['plots']}")
    for name, score in scores.items():
        goals[f"{name}_orders_median_le_{ORDERS_MS_MAX:.0f}ms"] = score["ms_median"] <= ORDERS_MS_MAX
        if score["ms_median"] > ORDERS_MS_MAX:
            problems.append(f"{name}: orders {score['ms_median']:.1f} ms per plot (median) > {ORDERS_MS_MAX:.0f} ms")
    for name, part in (built or {}).items():
        goals[f"{name}_built_stage_checks_all_pass"] = part["passed"] == part["total"]
        if part["passed"] < part["total"]:
            problems.append(f"{name} built shots: {part['total'] - part['passed']} of {part['total']} stage checks fail")

    if args.json:
        for name in (name for name in HIDDEN if name in (built or {})):
            built[name].pop("failures")
        for name, score in scores.items():
            if not args.misses or name in HIDDEN:
                score.pop("misses", None)
        print(json.dumps({"sets": scores, "built": built, "problems": problems,
                          "held_out_misses_hidden": held_misses is not None or STAGE_HELDOUT in (built or {})},
                         indent=2, default=str))
    else:
        if scores:
            print_sets(scores)
        if args.misses:
            for name in (name for name in scores if name not in HIDDEN):
                for miss in scores[name]["misses"]:
                    print(f"  MISS {name} {miss['id']} {json.dumps(miss['check'])}\n       {miss['plot']}\n"
                          f"       {miss['problem'] or ''} {json.dumps(miss['orders'])}")
        if built is not None:
            print_built(built, args.misses)
        print("\n" + ("OK" if not problems else "FAIL: " + "; ".join(problems)))
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
