"""The action vocabulary in words, and the one search for the known actions nearest to a writer's words.

The plot parser names an unknown verb's nearest actions, ``orders`` the nearest interactions of a
described one, and the motion module (``act``, the build's "unplayed" line) the action it may play
in its place; all of them rank with :func:`nearest`. The canonical names are the CONTRACT's
(issue 13): single-person clips of ``pipeline/motion/act.py`` and two-person ones of
``pipeline/motion/interaction_library.py``. This module sits below both (DESIGN §8: the plot
package does not import motion); tests keep the names here equal to the libraries'.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence

import numpy as np

#: canonical single-person action -> the few words that say it
ACT_WORDS = {
    "look": "look at something", "look_around": "look around", "look_window": "look out of the window",
    "point": "point at something", "nod": "nod", "shake_head": "shake the head", "shrug": "shrug",
    "clap": "clap hands", "cheer": "cheer with raised arms", "cross_arms": "cross the arms", "kneel": "kneel down",
    "crouch": "crouch down", "pick_up": "pick something up", "put_down": "put something down", "jump": "jump",
    "stretch": "stretch the arms", "phone": "talk on the phone", "drink": "drink from a cup", "read": "read a book",
    "write": "write on paper", "type": "type on a keyboard", "tiptoe": "tiptoe quietly", "pace": "pace back and forth",
    "collapse": "collapse onto a seat", "storm_off": "storm off angrily", "wave": "wave a hand",
    "bow": "bow",
}
#: canonical two-person action -> the few words that say it
INTERACTION_WORDS = {
    "hug": "hug each other", "handshake": "shake hands", "talk": "talk to each other", "high_five": "high five",
    "wave": "wave at someone", "punch": "punch someone", "slap": "slap someone", "push": "push someone away",
    "dance": "dance together", "bow": "bow to someone", "hold_hands": "hold hands",
    "pat_shoulder": "pat someone on the shoulder", "photo": "take a photo together",
    "twirl": "twirl someone around", "kiss": "kiss someone", "kick": "kick someone", "tickle": "tickle someone",
    "side_hug": "comfort someone with a hug from the side", "hand_over": "hand something over",
    "help_up": "help someone up",
}


def nearest(words: str, phrases: Sequence[tuple[str, str]], count: int = 3) -> list[tuple[str, float]]:
    """Return the ``count`` names whose phrases are nearest to ``words``, nearest first.

    A name scores its best phrase: the larger of the cosine similarity of all-MiniLM-L6-v2
    sentence embeddings, and the spelling ratio of the words to the name itself (a typo,
    "clapp"). Ties keep the order of ``phrases``.

    Parameters
    ----------
    words : str
        An action name or the writer's words ("kneels down and proposes").
    phrases : sequence of (str, str)
        (name, phrase) rows; a name may have several rows.
    count : int
        How many names to return.

    Returns
    -------
    list of (str, float)
        (name, similarity in [-1, 1], rounded to 4 places), at most ``count``.
    """
    from pipeline.text.embed import embed

    cleaned = (words or "").strip().rstrip(".").lower()
    key = cleaned.replace(" ", "_").replace("-", "_")
    cosine = embed([phrase for _, phrase in phrases]) @ embed([cleaned or "nothing"])[0]
    best: dict[str, float] = {}
    for (name, _), score in zip(phrases, cosine):
        spelling = difflib.SequenceMatcher(None, key, name).ratio()
        best[name] = max(best.get(name, -np.inf), float(score), spelling)
    ranked = sorted(best.items(), key=lambda item: -item[1])[:count]
    return [(name, round(min(score, 1.0), 4)) for name, score in ranked]


def action_phrases() -> list[tuple[str, str]]:
    """Return (name, phrase) rows of the single-person actions: each name spoken, and its words."""
    return [row for name, words in ACT_WORDS.items() for row in ((name, name.replace("_", " ")), (name, words))]


def closest_actions(words: str, count: int = 3) -> list[tuple[str, float]]:
    """Return the ``count`` single-person actions nearest to the writer's words, nearest first.

    Parameters
    ----------
    words : str
        An action as written ("proposes to her") or a misspelt name ("clapp").
    count : int
        How many to return.

    Returns
    -------
    list of (str, float)
        (canonical action name, similarity) as :func:`nearest`.
    """
    return nearest(words, action_phrases(), count)
