"""Benchmark the offline plot parser on tests/plot/plots.json.

Prints the share of expected key actions found (in order) and milliseconds per
plot after the model has loaded. Run: ``python bench/orders.py [-v]``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels
from pipeline.plot.parser import load_nlp, parse_plot
from pipeline.plot.validate import check_valid, validate_and_repair

PLOTS = Path(__file__).resolve().parents[1] / "tests" / "plot" / "plots.json"


def action_keys(order) -> list[str]:
    """Return an order as the key-action strings used in plots.json.

    plots.json predates opening states (issue 13): a ``start`` at X counts as having
    gone to X (``walk:X``), and in a seated pose as having sat or lain there too; an
    interaction is keyed by its library name and its text.
    """
    if order.kind == "start":
        return [f"walk:{order.target}"] + ([f"{order.pose}:{order.target}"] if order.pose != "stand" else [])
    if order.kind == "interact":
        return [f"interact:{order.action or ''} {order.text}"]
    if order.kind == "act":
        return [f"act:{order.action or 'unknown'}"]
    if order.kind == "stand":
        return ["stand"]
    return [f"{order.kind}:{order.target}"]


def matches(expected: str, produced: str) -> bool:
    """Return whether a produced key action satisfies an expected one."""
    if expected.startswith("interact:"):
        return produced.startswith("interact:") and any(word in produced for word in expected[9:].split("|"))
    return expected == produced


def matched_in_order(expected: list[str], produced: list[str]) -> int:
    """Return the length of the longest common subsequence under ``matches``."""
    table = [[0] * (len(produced) + 1) for _ in range(len(expected) + 1)]
    for i, e in enumerate(expected):
        for j, p in enumerate(produced):
            table[i + 1][j + 1] = table[i][j] + 1 if matches(e, p) else max(table[i][j + 1], table[i + 1][j])
    return table[-1][-1]


def score(cases: list[dict], scenes: dict) -> dict:
    """Return key-action accuracy, validity and timing over the cases.

    Returns
    -------
    dict
        ``right``, ``total``, ``accuracy``, ``invalid`` (count), ``ms_per_plot``,
        ``misses`` (plot, character, expected, produced).
    """
    right = total = invalid = 0
    misses = []
    seconds = 0.0
    for case in cases:
        labels = SceneLabels(scenes[case["scene"]])
        start = time.perf_counter()
        try:
            orders = validate_and_repair(parse_plot(case["plot"], case["cast"], labels), labels)
        except OrderError as error:
            orders, failure = None, str(error)
        seconds += time.perf_counter() - start
        invalid += orders is None or bool(check_valid(orders, labels))
        for name, expected in case["expected"].items():
            produced = [key for o in orders.characters.get(name, []) for key in action_keys(o)] if orders else [failure]
            found = matched_in_order(expected, produced)
            right += found
            total += len(expected)
            if found < len(expected):
                misses.append((case["plot"], name, expected, produced))
    return {
        "right": right,
        "total": total,
        "accuracy": right / total,
        "invalid": invalid,
        "ms_per_plot": 1000 * seconds / len(cases),
        "misses": misses,
    }


def main() -> None:
    """Print the benchmark numbers (``-v`` also prints each miss)."""
    data = json.loads(PLOTS.read_text())
    load_nlp()
    parse_plot("Jack sits on the sofa.", {}, SceneLabels(data["scenes"]["living_room"]))
    result = score(data["plots"], data["scenes"])
    if "-v" in sys.argv:
        for plot, name, expected, produced in result["misses"]:
            print(f"MISS {name}: {plot}\n  expected {expected}\n  produced {produced}")
    print(
        f"key actions right: {result['right']}/{result['total']} = {100 * result['accuracy']:.1f}%  "
        f"invalid outputs: {result['invalid']}  ms per plot: {result['ms_per_plot']:.1f}"
    )


if __name__ == "__main__":
    main()
