"""Body fixtures: two characters (male and female) built from the anny cache (built here if missing)."""

import pytest

from pipeline.body.model import build_body


@pytest.fixture(scope="session")
def male():
    return build_body(0.0, 11)


@pytest.fixture(scope="session")
def female():
    return build_body(1.0, 12)
