"""Farm fixtures: two built shots with their own render folders, and a no-leftover-processes check."""
from __future__ import annotations

import shutil
import time
from pathlib import Path

import psutil
import pytest

from pipeline.graph import build
from pipeline.modules import registry
from pipeline.shot import Shot
from tests.conftest import copy_shot

TINY = {"res": (64, 36), "spp": 4, "denoise": False}


@pytest.fixture(scope="session")
def farm_shots(built_shots, tmp_path_factory) -> list[Path]:
    """Two copies of the built bedroom shot, ``s1/shot.usda`` and ``s2/shot.usda``, built."""
    root = tmp_path_factory.mktemp("farm")
    shots = [copy_shot(built_shots("bedroom"), root / name) for name in ("s1", "s2")]
    for shot in shots:
        build(Shot(shot), registry())
    return shots


@pytest.fixture
def shots(farm_shots, monkeypatch) -> list[Path]:
    """The farm shots with empty render folders (``<shot folder>/renders/``)."""
    monkeypatch.delenv("CRAFTER_RENDERS", raising=False)
    for shot in farm_shots:
        shutil.rmtree(shot.parent / "renders", ignore_errors=True)
    return farm_shots


@pytest.fixture(autouse=True)
def no_leftover_processes():
    """Fail a test that leaves worker processes running after it.

    multiprocessing's resource tracker is not counted: it lives as long as the test process.
    """
    yield
    deadline = time.time() + 10
    while (children := _children()) and time.time() < deadline:
        time.sleep(0.2)
    assert not children, f"processes left behind: {[c.cmdline()[:3] for c in children]}"


def _children() -> list[psutil.Process]:
    children = []
    for child in psutil.Process().children(recursive=True):
        try:
            if child.status() != psutil.STATUS_ZOMBIE and \
                    "resource_tracker" not in " ".join(child.cmdline()):
                children.append(child)
        except psutil.NoSuchProcess:
            pass
    return children
