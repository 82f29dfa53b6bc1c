"""Fixtures: one body, and the preset scenes baked straight from their room (no USD round trip)."""
import pytest

from bench.scenarios.presets import preset_grid
from pipeline.body.model import build_body


@pytest.fixture(scope="session")
def body():
    return build_body(0.0, 1)


@pytest.fixture(scope="session")
def grids():
    return preset_grid
