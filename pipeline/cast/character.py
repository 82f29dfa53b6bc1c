"""``Character``: a named body plus its look (per-region colours from a seeded palette)."""

import dataclasses

import numpy as np

from pipeline.body.model import BodyModel, build_body
from pipeline.body.regions import REGION_NAMES

#: Skin tones (linear-ish sRGB in [0, 1]) from light to deep, sampled per character.
SKIN_TONES = (
    (0.96, 0.80, 0.69), (0.91, 0.72, 0.60), (0.85, 0.64, 0.50), (0.78, 0.57, 0.43),
    (0.66, 0.46, 0.33), (0.55, 0.37, 0.26), (0.43, 0.29, 0.20), (0.33, 0.22, 0.16),
)
HAIR_COLOURS = (
    (0.08, 0.06, 0.05), (0.20, 0.13, 0.08), (0.36, 0.24, 0.14), (0.55, 0.40, 0.22),
    (0.78, 0.64, 0.40), (0.52, 0.22, 0.10), (0.45, 0.45, 0.45),
)
SHIRT_COLOURS = (
    (0.80, 0.15, 0.15), (0.15, 0.35, 0.70), (0.20, 0.55, 0.30), (0.95, 0.80, 0.25),
    (0.55, 0.25, 0.60), (0.92, 0.92, 0.90), (0.95, 0.50, 0.20), (0.25, 0.60, 0.65),
    (0.85, 0.45, 0.60),
)
TROUSER_COLOURS = (
    (0.12, 0.18, 0.35), (0.20, 0.20, 0.22), (0.45, 0.38, 0.28), (0.30, 0.33, 0.25),
    (0.55, 0.52, 0.46), (0.10, 0.10, 0.10),
)
SHOE_COLOURS = ((0.08, 0.08, 0.08), (0.35, 0.20, 0.10), (0.90, 0.90, 0.90), (0.50, 0.12, 0.10))


def sample_palette(seed: int) -> dict:
    """Return {region: (r, g, b)} colours in [0, 1] for ``REGION_NAMES``, drawn from ``seed``."""
    rng = np.random.default_rng([int(seed), 7])
    pick = lambda colours: tuple(float(c) for c in colours[rng.integers(len(colours))])  # noqa: E731
    return {
        "hair": pick(HAIR_COLOURS),
        "skin": pick(SKIN_TONES),
        "shirt": pick(SHIRT_COLOURS),
        "trousers": pick(TROUSER_COLOURS),
        "shoes": pick(SHOE_COLOURS),
    }


@dataclasses.dataclass(frozen=True, eq=False)
class Character:
    """A cast member: name, body and look.

    Attributes
    ----------
    name : str
        Prim name under ``/Shot/Cast`` (a valid USD identifier).
    gender : float
        0 male .. 1 female.
    seed : int
    body : BodyModel
    palette : dict[str, tuple[float, float, float]]
        Colour per region of ``REGION_NAMES``.
    """

    name: str
    gender: float
    seed: int
    body: BodyModel
    palette: dict

    @classmethod
    def create(cls, name: str, gender: float, seed: int, params: dict | None = None) -> "Character":
        """Return a character whose body and palette are drawn from ``seed``.

        ``params`` may override body parameters (see ``build_body``) and colours
        (keys ``colour_<region>`` with an (r, g, b) value in [0, 1]).
        """
        params = dict(params or {})
        palette = sample_palette(seed)
        for region in REGION_NAMES:
            if f"colour_{region}" in params:
                palette[region] = tuple(float(c) for c in params.pop(f"colour_{region}"))
        return cls(name=name, gender=float(gender), seed=int(seed), body=build_body(gender, seed, params), palette=palette)
