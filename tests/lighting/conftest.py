"""Lighting fixtures: a living-room shot built through scene, lighting, orders and cast only."""
from __future__ import annotations

import pytest

from pipeline.cli import main


@pytest.fixture(scope="session")
def lit_shot(tmp_path_factory):
    """The living room with Jack and Amy in their rest poses (no motion), lit by the rig."""
    shot = tmp_path_factory.mktemp("lit") / "shot.usda"
    assert main(["new", str(shot), "--scene", "living_room", "--plot", "Jack waves to Amy.",
                 "--cast", "Jack:male,Amy:female"]) == 0
    assert main(["build", str(shot), "--only", "scene,lighting,orders,cast"]) == 0
    return shot
