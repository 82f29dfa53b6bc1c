"""Fixtures of the augmentation tests: two bodies."""
import pytest

from pipeline.body.model import build_body


@pytest.fixture(scope="session")
def bodies():
    """Two characters of different shape, keyed A and B."""
    return {"A": build_body(0.0, 1), "B": build_body(1.0, 2)}
