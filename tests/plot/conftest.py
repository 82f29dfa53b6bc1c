"""Shared fixtures: the test plots, their scenes, and the spaCy model loaded once."""

import json
from pathlib import Path

import pytest

from pipeline.plot.labels import SceneLabels

DATA = json.loads((Path(__file__).parent / "plots.json").read_text())


@pytest.fixture(scope="session")
def nlp():
    from pipeline.plot.parser import load_nlp

    return load_nlp()


@pytest.fixture(scope="session")
def scenes() -> dict[str, SceneLabels]:
    return {name: SceneLabels(instances) for name, instances in DATA["scenes"].items()}


@pytest.fixture(scope="session")
def plots() -> list[dict]:
    return DATA["plots"]
