"""The embedding matcher: calibrated threshold, normalised cached vectors."""

import numpy as np
import pytest

from pipeline.text.embed import LABEL_THRESHOLD, best_label, embed
from pipeline.plot.labels import resolve_label

LABELS = ["sofa", "armchair", "coffee_table", "tv", "bookshelf", "door", "window", "plant", "lamp",
          "bed", "nightstand", "wardrobe", "desk", "chair"]


@pytest.fixture(scope="module")
def model():
    embed(["warm up"])


@pytest.mark.parametrize("phrase, label", [("doorway", "door"), ("bedside table", "nightstand"), ("bookcase", "bookshelf"),
                                           ("entrance", "door"), ("mattress", "bed")])
def test_paraphrases_clear_threshold(model, phrase, label):
    assert best_label(phrase, LABELS)[0] == label


@pytest.mark.parametrize("phrase", ["grand piano", "computer", "room", "fridge", "car", "guitar"])
def test_unrelated_objects_stay_below(model, phrase):
    found, similarity = best_label(phrase, LABELS)
    assert found is None and similarity < LABEL_THRESHOLD


def test_vectors_normalised_and_cached(model):
    vectors = embed(["a", "b", "a"])
    assert vectors.shape == (3, 384) and vectors.dtype == np.float32
    assert np.allclose(np.linalg.norm(vectors, axis=1), 1, atol=1e-5) and np.array_equal(vectors[0], vectors[2])


def test_resolve_prefers_lexicon(model):
    from pipeline.plot.labels import SceneLabels

    labels = SceneLabels({label: [label] for label in LABELS})
    assert resolve_label("telly", labels) == ("tv", "synonym")
    assert resolve_label("doorway", labels) == ("door", "synonym")
    assert resolve_label("dressing table", labels)[1] in ("embedding", "none")
    assert resolve_label("grand piano", labels) == (None, "none")
