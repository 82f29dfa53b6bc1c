"""Cast fixtures: the default cast layer and its stage."""

import pytest
from pxr import Usd

from pipeline.cast.build import DEFAULT_CAST, build_cast_layer


@pytest.fixture(scope="session")
def cast_layer():
    return build_cast_layer(DEFAULT_CAST, 0)


@pytest.fixture(scope="session")
def cast_stage(cast_layer):
    return Usd.Stage.Open(cast_layer)
