"""The set the label-matching threshold is calibrated on (``bench/labels.py``), kept apart
from the phrases the tests check (``tests/plot/test_embed.py`` asserts the two are disjoint).

Paraphrases name a scene label in other words; unrelated phrases are objects and places a
plot may mention that no label of the living room or bedroom means.
"""
import numpy as np

LABELS = ("sofa", "armchair", "coffee_table", "tv", "bookshelf", "door", "window", "plant", "lamp",
          "bed", "nightstand", "wardrobe", "desk", "chair")

PARAPHRASES = {
    "couch": "sofa", "settee": "sofa", "loveseat": "sofa", "easy chair": "armchair", "recliner": "armchair",
    "television": "tv", "tv set": "tv", "bookshelves": "bookshelf", "book shelf": "bookshelf",
    "front door": "door", "back door": "door", "doorframe": "door", "windowpane": "window",
    "window pane": "window", "house plant": "plant", "potted plant": "plant", "floor lamp": "lamp",
    "desk lamp": "lamp", "lampshade": "lamp", "double bed": "bed", "bedframe": "bed", "bed frame": "bed",
    "night table": "nightstand", "bedside cabinet": "nightstand", "closet": "wardrobe", "armoire": "wardrobe",
    "writing desk": "desk", "office desk": "desk", "dining chair": "chair", "office chair": "chair",
    "low table": "coffee_table", "cocktail table": "coffee_table",
}

UNRELATED = ("piano", "oven", "bicycle", "painting", "ceiling", "kitchen", "bathtub", "staircase", "microwave",
             "printer", "treadmill", "aquarium", "dog", "toilet", "sink", "laptop", "garden", "hallway",
             "mirror", "clock", "radiator", "fireplace", "curtain", "vase", "floor", "wall", "stove",
             "dishwasher")


def calibrate(best_match, paraphrases: dict = PARAPHRASES, unrelated=UNRELATED) -> dict:
    """Return the similarity threshold that matches a calibration set best, and the plateau around it.

    A paraphrase counts as right when its best match is the intended one and clears the
    threshold; an unrelated phrase when it does not clear it. Every similarity is a
    candidate boundary; the threshold is the middle of the widest run of best accuracy.
    Any matcher by similarity calibrates this way (labels here; interaction texts alike).

    Parameters
    ----------
    best_match : callable
        ``best_match(phrase) -> (match, similarity)``: the nearest candidate whatever its score,
        e.g. ``lambda p: best_label(p, LABELS, threshold=0.0)``.
    paraphrases : dict of str to str
        Phrase -> the match it means (default: this module's label paraphrases).
    unrelated : sequence of str
        Phrases that mean none of the candidates.

    Returns
    -------
    dict
        ``threshold``, ``plateau`` (low, high), ``accuracy`` (fraction of the set right there),
        and ``similarities`` (phrase -> (best match, similarity)).
    """
    found = {phrase: best_match(phrase) for phrase in (*paraphrases, *unrelated)}
    right_label = np.array([found[p][0] == match for p, match in paraphrases.items()])
    positive = np.array([found[p][1] for p in paraphrases])
    negative = np.array([found[p][1] for p in unrelated])
    edges = np.unique(np.concatenate([positive, negative, [0.0, 1.0]]))
    # Between consecutive similarities the accuracy is constant: score each gap by its middle.
    middles = 0.5 * (edges[:-1] + edges[1:])
    correct = np.array([np.sum(right_label & (positive >= t)) + np.sum(negative < t) for t in middles])
    best = np.flatnonzero(correct == correct.max())
    runs = np.split(best, np.flatnonzero(np.diff(best) > 1) + 1)
    widest = max(runs, key=lambda run: edges[run[-1] + 1] - edges[run[0]])
    low, high = float(edges[widest[0]]), float(edges[widest[-1] + 1])
    return {"threshold": round(0.5 * (low + high), 3), "plateau": (low, high),
            "accuracy": float(correct.max() / (len(paraphrases) + len(unrelated))),
            "similarities": {phrase: (label, round(similarity, 4)) for phrase, (label, similarity) in found.items()}}
