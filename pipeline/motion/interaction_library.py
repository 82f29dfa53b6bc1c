"""The interaction library: what two people can do together, and text -> interaction by meaning.

Each interaction has several English phrasings; an order's text is matched to the nearest
phrasing by cosine similarity of all-MiniLM-L6-v2 sentence embeddings (the paper retrieves
with CLIP, which ships no weights here). Tempo and intensity come from adverbs in the text.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pipeline.errors import MotionError

#: Below this cosine similarity an order's text names no interaction we know. Calibrated in
#: tests/interaction/test_library.py: paraphrases ("embrace", "greet with a handshake", "kisses")
#: score >= 0.5; unrelated ones ("the cat sleeps", "proposes", "they juggle", "they cook dinner")
#: < 0.5 (0.4 let "they juggle" through as a high five).
SIMILARITY_THRESHOLD = 0.5


@dataclass(frozen=True)
class InteractionSpec:
    """One library interaction.

    Attributes
    ----------
    name : str
    phrasings : tuple of str
        Descriptions matched against order texts.
    distance_m : float
        Pelvis-to-pelvis distance while interacting, metres.
    layout : {"face", "side"}
        Face to face, or side by side facing the same way (the partner on the first one's left).
    duration_s : float
        Length at tempo 1, seconds.
    variants : tuple of (str, tuple of str)
        Named variants and the words of an order's text that pick them (``("cheek", ("cheek",))``).
    variant : str
        The variant a match picked ("" for the plain interaction).
    mutual : bool
        Both do it to each other (a hug: they meet halfway); False: one does it to the other
        (a slap: the actor comes to the receiver). Orders' roles, when given, decide instead.
    """

    name: str
    phrasings: tuple
    distance_m: float
    layout: str
    duration_s: float
    variants: tuple = ()
    variant: str = ""
    mutual: bool = True


LIBRARY = (
    InteractionSpec("hug", ("the two people hug each other", "they embrace", "one person hugs the other tightly",
                            "they give each other a warm hug", "they hold each other in their arms", "they hug", "hugs"),
                    0.42, "face", 4.0),
    InteractionSpec("handshake", ("they shake hands", "one person shakes the other's hand",
                                  "they greet each other with a handshake", "they make a deal and shake on it"),
                    0.62, "face", 3.5),
    InteractionSpec("talk", ("they talk to each other", "they have a conversation", "they exchange a few words",
                             "one person tells the other a story", "they chat and gesture", "they argue"),
                    1.05, "face", 4.5),
    InteractionSpec("high_five", ("they high five", "they give each other a high five", "they slap hands in the air",
                                  "they celebrate with a high-five"), 0.8, "face", 3.0),
    InteractionSpec("wave", ("they wave at each other", "one person waves hello", "they wave goodbye",
                             "they greet each other from a distance by waving"), 1.35, "face", 3.5),
    InteractionSpec("punch", ("one person punches the other", "they fight", "one throws a punch and the other blocks it",
                              "they box each other", "one person hits the other"), 0.88, "face", 3.5, mutual=False),
    InteractionSpec("slap", ("one person slaps the other", "one slaps the other across the face",
                             "a slap in the face"), 0.72, "face", 3.0, mutual=False),
    InteractionSpec("push", ("one person pushes the other", "one shoves the other away", "they push each other"),
                    0.68, "face", 3.0, mutual=False),
    InteractionSpec("dance", ("they dance together", "they dance holding hands", "they sway to the music together",
                              "a waltz"), 0.72, "face", 5.0),
    InteractionSpec("bow", ("they bow to each other", "one person bows", "they bow politely",
                            "they greet each other with a bow"), 1.3, "face", 3.5),
    InteractionSpec("hold_hands", ("they hold hands", "they stand hand in hand", "one takes the other's hand",
                                   "they hold each other's hand"), 0.5, "side", 4.0),
    InteractionSpec("pat_shoulder", ("one person pats the other on the shoulder", "one comforts the other",
                                     "one consoles the other with a hand on the shoulder",
                                     "one puts a hand on the other's shoulder", "one cheers the other up"),
                    0.62, "face", 4.0, mutual=False),
    InteractionSpec("photo", ("they take a photo together", "they take a selfie", "they pose for a picture together",
                              "they take a picture of themselves"), 0.6, "side", 4.0),
    InteractionSpec("twirl", ("one person twirls the other", "one spins the other under a raised arm",
                              "one twirls the other around", "one turns once under the other's raised hand"),
                    0.65, "face", 4.5, mutual=False),
    InteractionSpec("kiss", ("they kiss", "one person kisses the other", "they kiss on the lips", "they share a kiss",
                             "one kisses the other on the cheek", "a peck on the cheek"), 0.42, "face", 3.5,
                    variants=(("cheek", ("cheek",)),)),
    InteractionSpec("kick", ("one person kicks the other", "one kicks the other in the shin",
                             "one kicks the other's leg", "a kick to the leg"), 0.78, "face", 3.0, mutual=False),
    InteractionSpec("tickle", ("one person tickles the other", "one tickles the other's sides",
                               "one tickles the other until they laugh"), 0.5, "face", 3.5, mutual=False),
    InteractionSpec("side_hug", ("one puts an arm around the other's shoulders", "a hug from the side",
                                 "one holds the other close from the side", "one wraps an arm around the other"),
                    0.56, "side", 4.5, mutual=False),
    InteractionSpec("hand_over", ("one hands the other something", "one gives the other an object",
                                  "one passes something to the other", "one hands the other a cup",
                                  "one hands over the keys"),
                    0.68, "face", 3.5, mutual=False),
    InteractionSpec("help_up", ("one helps the other up", "one pulls the other to their feet",
                                "one helps the other stand up", "one gives the other a hand up",
                                "one helps the other to their feet"), 0.6, "face", 4.5, mutual=False),
)
BY_NAME = {spec.name: spec for spec in LIBRARY}

_FAST = ("quick", "fast", "brief", "hurried", "rapid", "short")
_SLOW = ("slow", "long", "lingering", "leisurely", "calm", "warm", "tender")
_STRONG = ("hard", "angr", "fierce", "violent", "tight", "strong", "furious", "enthusiastic", "excited", "wild")
_SOFT = ("gentl", "soft", "light", "shy", "tired", "weak", "timid", "polite")


@dataclass(frozen=True)
class Match:
    """An order text matched to the library.

    Attributes
    ----------
    spec : InteractionSpec
    similarity : float
        Cosine similarity of the text to the nearest phrasing, in [-1, 1].
    tempo : float
        Speed factor (> 1 faster, shorter clip).
    intensity : float
        Amplitude factor of the gestures.
    """

    spec: InteractionSpec
    similarity: float
    tempo: float
    intensity: float


def style_from_text(text: str) -> tuple[float, float]:
    """Return (tempo, intensity) from adverbs and adjectives in ``text``; (1, 1) when it says none."""
    words = text.lower().split()
    tempo = 1.0 + 0.3 * any(w.startswith(_FAST) for w in words) - 0.25 * any(w.startswith(_SLOW) for w in words)
    intensity = 1.0 + 0.3 * any(w.startswith(_STRONG) for w in words) - 0.35 * any(w.startswith(_SOFT) for w in words)
    return float(tempo), float(intensity)


def with_variant(spec: InteractionSpec, text: str | None) -> InteractionSpec:
    """Return ``spec`` with the variant the text's words pick ("on the cheek" -> a kiss's ``cheek``), else as is."""
    words = (text or "").lower().replace(".", " ").replace(",", " ").split()
    for variant, triggers in spec.variants:
        if any(word.startswith(trigger) for word in words for trigger in triggers):
            return replace(spec, variant=variant)
    return spec


def rank_interactions(text: str) -> list[tuple[InteractionSpec, float]]:
    """Return every library interaction with its best cosine similarity to ``text``, nearest first."""
    from pipeline.text.embed import embed

    phrasings = [p for spec in LIBRARY for p in spec.phrasings]
    owners = [spec.name for spec in LIBRARY for _ in spec.phrasings]
    cleaned = (text or "").strip().rstrip(".").lower()
    similarities = embed(phrasings) @ embed([cleaned])[0]
    best = {}
    for name, score in zip(owners, similarities):
        best[name] = max(best.get(name, -1.0), float(score))
    return sorted(((BY_NAME[name], score) for name, score in best.items()), key=lambda pair: -pair[1])


def match_interaction(text: str, threshold: float = SIMILARITY_THRESHOLD, where: str | None = None) -> Match:
    """Return the library interaction nearest in meaning to ``text``.

    Parameters
    ----------
    text : str
        The order's interaction text ("the two people hug each other.").
    threshold : float
        Least similarity accepted.
    where : str, optional
        Names the order in the error.

    Raises
    ------
    MotionError
        When no phrasing reaches ``threshold``; the message lists the supported interactions.
    """
    spec, score = rank_interactions(text)[0]
    if score < threshold:
        raise MotionError(f"no known interaction matches {text!r} (nearest: {spec.name}, similarity "
                          f"{score:.2f} < {threshold}); supported: {', '.join(s.name for s in LIBRARY)}", where=where)
    tempo, intensity = style_from_text((text or "").strip().rstrip(".").lower())
    return Match(with_variant(spec, text), score, tempo, intensity)


def named_interaction(name: str, text: str | None, where: str | None = None) -> Match:
    """Return the library interaction called ``name`` (an order's ``action``), styled by ``text``; similarity 1."""
    if name not in BY_NAME:
        raise MotionError(f"the interaction library has no {name!r}; supported: "
                          f"{', '.join(s.name for s in LIBRARY)}", where=where)
    tempo, intensity = style_from_text((text or "").strip().rstrip(".").lower())
    return Match(with_variant(BY_NAME[name], text), 1.0, tempo, intensity)
