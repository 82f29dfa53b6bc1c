"""The hand-written test set: key actions right, every output valid, fast enough."""

import importlib.util
import time
from pathlib import Path

from conftest import DATA
from pipeline.plot.parser import parse_plot
from pipeline.text.actions import closest_actions

_spec = importlib.util.spec_from_file_location("bench_orders", Path(__file__).parents[2] / "bench" / "orders.py")
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


def test_key_actions_at_least_95_percent(nlp, plots):
    result = bench.score(plots, DATA["scenes"])
    assert len(plots) >= 40
    assert result["invalid"] == 0
    assert result["accuracy"] >= 0.95, result["misses"]


def test_under_50_ms_per_plot(nlp, plots, scenes):
    closest_actions("load the embedding model")  # "after load": unknown actions name their nearest ones
    parse_plot(plots[0]["plot"], plots[0]["cast"], scenes[plots[0]["scene"]])  # and the word lists
    start = time.perf_counter()
    for case in plots:
        parse_plot(case["plot"], case["cast"], scenes[case["scene"]])
    assert (time.perf_counter() - start) / len(plots) < 0.05


def test_deterministic(nlp, plots, scenes):
    case = plots[0]
    first = parse_plot(case["plot"], case["cast"], scenes[case["scene"]])
    assert parse_plot(case["plot"], case["cast"], scenes[case["scene"]]) == first
