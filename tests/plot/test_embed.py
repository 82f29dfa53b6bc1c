"""The embedding matcher: clear cases on either side of the calibrated threshold, normalised cached vectors."""

import numpy as np
import pytest

from bench.scenarios.label_calibration import PARAPHRASES as PARAPHRASES_CALIBRATION
from bench.scenarios.label_calibration import UNRELATED as UNRELATED_CALIBRATION
from pipeline.text.embed import LABEL_THRESHOLD, best_label, embed
from pipeline.plot.labels import resolve_label

LABELS = ["sofa", "armchair", "coffee_table", "tv", "bookshelf", "door", "window", "plant", "lamp",
          "bed", "nightstand", "wardrobe", "desk", "chair"]


@pytest.fixture(scope="module")
def model():
    embed(["warm up"])


#: How far from the threshold a phrase must lie for a test to say which side it falls on.
#: Nearer ones (entrance/door 0.654, computer/desk 0.616) are left to the calibration.
MARGIN = 0.03
PARAPHRASES = [("doorway", "door"), ("bedside table", "nightstand"), ("bookcase", "bookshelf"), ("mattress", "bed"),
               ("wooden door", "door"), ("reading lamp", "lamp"), ("study desk", "desk")]
UNRELATED = ["grand piano", "room", "fridge", "car", "guitar", "banana", "umbrella"]


@pytest.mark.parametrize("phrase, label", PARAPHRASES)
def test_paraphrases_clear_threshold(model, phrase, label):
    found, similarity = best_label(phrase, LABELS)
    assert found == label and similarity >= LABEL_THRESHOLD + MARGIN


@pytest.mark.parametrize("phrase", UNRELATED)
def test_unrelated_objects_stay_below(model, phrase):
    found, similarity = best_label(phrase, LABELS)
    assert found is None and similarity <= LABEL_THRESHOLD - MARGIN


def test_tests_do_not_use_the_calibration_set():
    tested = {phrase for phrase, _ in PARAPHRASES} | set(UNRELATED) | {"telly", "dressing table"}
    assert not tested & (set(PARAPHRASES_CALIBRATION) | set(UNRELATED_CALIBRATION))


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


def test_embeddings_come_back_from_disk_without_the_model(tmp_path, monkeypatch):
    """A process whose texts are all on disk never loads the model, and gets the same vectors."""
    import numpy as np

    from pipeline.text import embed as embedding

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    embedding.disk_folder.cache_clear()
    monkeypatch.setattr(embedding, "_cache", {})
    texts = ["Jack sits on the sofa", "they hug"]
    computed = embedding.embed(texts)
    assert len(list(embedding.disk_folder().glob("*.npy"))) == 2
    monkeypatch.setattr(embedding, "_cache", {})

    def no_model():
        raise AssertionError("the model was loaded for texts on disk")
    monkeypatch.setattr(embedding, "_model", no_model)
    assert np.array_equal(embedding.embed(texts[::-1]), computed[::-1])
    embedding.disk_folder.cache_clear()
