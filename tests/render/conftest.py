"""Render test fixtures: the tiny reference shot and the reference-update flag."""
from __future__ import annotations

from pathlib import Path

import pytest

from tests.render.stages import tiny_shot


def pytest_addoption(parser):
    parser.addoption("--update-render-references", action="store_true",
                     help="re-render tests/render/reference/ at high spp instead of comparing")


@pytest.fixture
def update_references(request) -> bool:
    return request.config.getoption("--update-render-references")


@pytest.fixture(scope="session")
def tiny_shot_path(tmp_path_factory) -> Path:
    """The tiny two-frame test shot (see ``stages.tiny_shot``), written once per session."""
    return tiny_shot(tmp_path_factory.mktemp("tiny") / "shot")
