"""Shared fixtures: the three presets, built once per test session (the furniture parse is cached)."""
import pytest

from pipeline.scene.presets import PRESETS, build_preset


@pytest.fixture(scope="session")
def preset_rooms():
    """Return ``{name: Room}`` for every preset."""
    return {name: build_preset(name) for name in PRESETS}
