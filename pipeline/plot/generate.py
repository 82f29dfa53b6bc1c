"""Random plots from a scene's labels when the shot has none (offline, seeded).

A small grammar: an opening that places each character, one to three middle
beats (walks, seats, an interaction), a closing beat. The text is then read by
the same parser as a user's plot, so generated plots exercise the same path.
"""

from __future__ import annotations

import numpy as np

from pipeline.errors import OrderError
from pipeline.plot.labels import SceneLabels

DEFAULT_CAST = {"Amy": "female", "Jack": "male"}

OPENINGS_SEATED = (
    "{a} is sitting on the {seat}.",
    "The scene opens with {a} sitting on the {seat}.",
    "{a} sits on the {seat}, waiting.",
)
OPENINGS_WALK = (
    "{a} walks over to the {thing}.",
    "{a} stands by the {thing}.",
    "{a} paces near the {thing}.",
)
ENTRANCES = (
    "{b} enters the room.",
    "{b} comes in through the door.",
    "A moment later {b} walks in.",
)
WALKS = (
    "{x} walks to the {thing}.",
    "Then {x} goes over to the {thing}.",
    "{x} heads for the {thing}.",
)
SEATS = ("{x} sits down on the {seat}.", "{x} takes a seat on the {seat}.")
LIES = ("{x} lies down on the {bed}.",)
STANDS = ("{x} stands up.", "{x} gets up.")
INTERACTIONS = (
    "They hug.",
    "They shake hands.",
    "{a} and {b} give each other a high five.",
    "They dance together.",
    "{b} hugs {a}.",
    "They wave at each other.",
)


def _pick(options, rng: np.random.Generator):
    return options[int(rng.integers(len(options)))]


def generate_plot(labels: SceneLabels, rng: np.random.Generator, cast: dict[str, str] | None = None) -> str:
    """Return a random two-character plot that uses the scene's objects.

    Parameters
    ----------
    labels : SceneLabels
        The scene's labels (needs at least one besides a door).
    rng : numpy.random.Generator
        Seeded from (shot seed, "orders").
    cast : dict of str to str, optional
        Two names -> genders; default Amy (female) and Jack (male).

    Returns
    -------
    str
        Plot prose for ``parse_plot``.
    """
    names = list(cast or DEFAULT_CAST)
    if len(names) != 2:
        raise OrderError(f"a generated plot needs two characters, the cast has {len(names)}", where="cast")
    things = [label.replace("_", " ") for label in labels.labels if label != labels.find("door")]
    if not things:
        raise OrderError("cannot generate a plot: the scene has no labelled objects", where="scene")
    seats = [label.replace("_", " ") for label in labels.sittable()]
    beds = [label.replace("_", " ") for label in labels.lieable()]
    a, b = (names if rng.random() < 0.5 else names[::-1])
    fill = {"a": a, "b": b}
    lines = []
    if seats and rng.random() < 0.6:
        lines.append(_pick(OPENINGS_SEATED, rng).format(seat=_pick(seats, rng), **fill))
        lines.append(_pick(STANDS, rng).format(x=a))
    else:
        lines.append(_pick(OPENINGS_WALK, rng).format(thing=_pick(things, rng), **fill))
    lines.append(_pick(ENTRANCES, rng).format(**fill) if labels.find("door") else f"{b} walks to the {_pick(things, rng)}.")
    for _ in range(int(rng.integers(1, 4))):
        x = a if rng.random() < 0.5 else b
        beat = rng.random()
        if beat < 0.4:
            lines.append(_pick(WALKS, rng).format(x=x, thing=_pick(things, rng)))
        elif beat < 0.7 and seats:
            lines.append(_pick(SEATS, rng).format(x=x, seat=_pick(seats, rng)))
            lines.append(_pick(STANDS, rng).format(x=x))
        elif beat < 0.85 and beds:
            lines.append(_pick(LIES, rng).format(x=x, bed=_pick(beds, rng)))
            lines.append(_pick(STANDS, rng).format(x=x))
        else:
            lines.append(_pick(WALKS, rng).format(x=x, thing=_pick(things, rng)))
    lines.append(_pick(INTERACTIONS, rng).format(**fill))
    if rng.random() < 0.5:
        lines.append(_pick(WALKS, rng).format(x=_pick((a, b), rng), thing=_pick(things, rng)))
    return " ".join(lines)
