"""Exchange fixtures: the session's built paper shot, and the real third-party readers when installed.

Blender (``.venv-blender``, bpy 5.0.1) and the Khronos glTF validator (``.node/``) come
with ``make setup``; where they are missing the tests that need them skip, except on CI
(``CI`` set), where a missing reader is a setup bug and fails.
"""
from __future__ import annotations

import os

import pytest

from pipeline.errors import CrafterError


def _require(what: str, missing: str | None) -> None:
    if missing is None:
        return
    if os.environ.get("CI"):
        pytest.fail(f"{what} is missing on CI ({missing}); `make setup` must install it")
    pytest.skip(f"{what} is not installed: {missing}")


@pytest.fixture(scope="session")
def blender():
    """Skip (fail on CI) unless Blender's Python module is installed."""
    from pipeline.exchange.blender import blender_python

    try:
        blender_python()
    except CrafterError as error:
        _require("Blender (bpy)", str(error))


@pytest.fixture(scope="session")
def gltf_validator():
    """Skip (fail on CI) unless Node.js and the Khronos glTF validator are installed."""
    from pipeline.exchange.gltf import GLTF_VALIDATOR, validator_command

    _require("the glTF validator", None if validator_command() else f"node or {GLTF_VALIDATOR}")


@pytest.fixture(scope="session")
def shot(paper_shot):
    """The paper's two-character shot of the session (Jack sits, Amy walks in, they hug)."""
    return paper_shot
