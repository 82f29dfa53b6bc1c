"""``Character``: a named body plus its look: a seeded palette, hair style and the garments,
hair and eyes generated from the body (``pipeline.cast.garments``), or a user's own rigged
character fitted to our skeleton (``Character.from_asset``)."""

import dataclasses
import re
from pathlib import Path

import numpy as np

from pipeline.body.model import BodyModel, build_body, frozen_array
from pipeline.body.regions import REGION_NAMES
from pipeline.cast.garments import HAIR_STYLE_ODDS, HAIR_STYLES, Surface, dress
from pipeline.errors import CastError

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
    (0.55, 0.25, 0.60), (0.84, 0.84, 0.82), (0.95, 0.50, 0.20), (0.25, 0.60, 0.65),
    (0.85, 0.45, 0.60),
)
TROUSER_COLOURS = (
    (0.12, 0.18, 0.35), (0.20, 0.20, 0.22), (0.45, 0.38, 0.28), (0.30, 0.33, 0.25),
    (0.55, 0.52, 0.46), (0.10, 0.10, 0.10),
)
SHOE_COLOURS = ((0.08, 0.08, 0.08), (0.35, 0.20, 0.10), (0.90, 0.90, 0.90), (0.50, 0.12, 0.10))
IRIS_COLOURS = ((0.16, 0.08, 0.03), (0.28, 0.16, 0.06), (0.12, 0.25, 0.42), (0.20, 0.30, 0.15), (0.35, 0.26, 0.12))
#: Least luminance difference between hair and skin, and least RGB distance between top and trousers.
MIN_CONTRAST = 0.2
MIN_OUTFIT_DISTANCE = 0.35
#: Colour names of a look: the body regions, then the eyes and brows.
LOOK_COLOURS = REGION_NAMES + ("iris", "brows")
#: UsdPreviewSurface roughness per look surface (matte cotton, denim, leather shoes, glossy hair).
ROUGHNESS = {"hair": 0.6, "brows": 0.6, "skin": 0.5, "shirt": 0.85, "trousers": 0.9, "shoes": 0.35,
             "sclera": 0.25, "iris": 0.3, "pupil": 0.2}


def _lightness(colour) -> float:
    """Return the Rec.709 luminance of a linear RGB colour."""
    return float(np.dot(colour, (0.2126, 0.7152, 0.0722)))


def sample_palette(seed: int) -> dict:
    """Return {region: (r, g, b)} colours in [0, 1] for ``REGION_NAMES``, drawn from ``seed``."""
    rng = np.random.default_rng([int(seed), 7])
    pick = lambda colours: tuple(float(c) for c in colours[rng.integers(len(colours))])  # noqa: E731
    palette = {
        "hair": pick(HAIR_COLOURS),
        "skin": pick(SKIN_TONES),
        "shirt": pick(SHIRT_COLOURS),
        "trousers": pick(TROUSER_COLOURS),
        "shoes": pick(SHOE_COLOURS),
        "iris": pick(IRIS_COLOURS),
    }
    # A head reads as a person when hair stands off the skin, an outfit when top and trousers
    # differ: redraw (a few times at most) what sits too close.
    for _ in range(8):
        if abs(_lightness(palette["hair"]) - _lightness(palette["skin"])) >= MIN_CONTRAST:
            break
        palette["hair"] = pick(HAIR_COLOURS)
    for _ in range(8):
        if np.linalg.norm(np.subtract(palette["shirt"], palette["trousers"])) >= MIN_OUTFIT_DISTANCE:
            break
        palette["trousers"] = pick(TROUSER_COLOURS)
    # Subtle variation around the drawn tone, so two characters of one tone still differ.
    palette["skin"] = tuple(float(np.clip(c * f, 0.0, 1.0)) for c, f in
                            zip(palette["skin"], 1.0 + rng.uniform(-0.04, 0.04, 3)))
    palette["brows"] = tuple(0.55 * c for c in palette["hair"])
    return palette


def sample_hair_style(seed: int, gender: float) -> str:
    """Return a hair style (one of ``HAIR_STYLES``) drawn from ``seed``, with odds by gender."""
    rng = np.random.default_rng([int(seed), 11])
    odds = (1 - gender) * np.array(HAIR_STYLE_ODDS[0.0]) + gender * np.array(HAIR_STYLE_ODDS[1.0])
    return HAIR_STYLES[int(rng.choice(len(HAIR_STYLES), p=odds / odds.sum()))]


def surfaces(palette: dict) -> dict:
    """Return the look's ``Surface`` per name (hair, brows, eyes, clothes) from a palette."""
    named = {name: Surface(name.capitalize(), palette[name], ROUGHNESS[name])
             for name in ("hair", "brows", "shirt", "trousers", "shoes")}
    named["iris"] = Surface("Iris", palette["iris"], ROUGHNESS["iris"], clearcoat=1.0)
    named["sclera"] = Surface("Sclera", (0.82, 0.80, 0.76), ROUGHNESS["sclera"], clearcoat=1.0)
    named["pupil"] = Surface("Pupil", (0.02, 0.02, 0.02), ROUGHNESS["pupil"], clearcoat=1.0)
    return named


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
        Its ``face_regions`` paint the skin under the hair cap in the hair colour.
    palette : dict[str, tuple[float, float, float]]
        Colour per name of ``LOOK_COLOURS``.
    hair_style : str
        One of ``HAIR_STYLES``.
    garments : tuple of Garment
        Hair, brows, eyes, top, bottom and shoes, skinned with the body.
    body_parts : tuple of (Surface, (n,) int32)
        A brought character's own materials and the body triangles each covers; empty for our
        bodies, whose triangles are looked up by clothing region.
    """

    name: str
    gender: float
    seed: int
    body: BodyModel
    palette: dict
    hair_style: str | None
    garments: tuple
    body_parts: tuple = ()

    def region_surface(self, region: str) -> Surface:
        """Return the look of a body region (one of ``REGION_NAMES``)."""
        return Surface(region.capitalize(), self.palette[region], ROUGHNESS[region])

    @classmethod
    def create(cls, name: str, gender: float, seed: int, params: dict | None = None) -> "Character":
        """Return a character whose body, palette and hair style are drawn from ``seed``.

        ``params`` may override body parameters (see ``build_body``), colours (keys
        ``colour_<name>`` for a name of ``LOOK_COLOURS``, an (r, g, b) value in [0, 1]) and the
        hair style (``hair_style``, one of ``HAIR_STYLES``).
        """
        params = dict(params or {})
        palette = sample_palette(seed)
        for colour in LOOK_COLOURS:
            if f"colour_{colour}" in params:
                palette[colour] = tuple(float(c) for c in params.pop(f"colour_{colour}"))
        style = params.pop("hair_style", None) or sample_hair_style(seed, gender)
        if style not in HAIR_STYLES:
            raise CastError(f"hair style {style!r} is not one of {', '.join(HAIR_STYLES)}", where=name)
        body = build_body(gender, seed, params)
        garments, regions = dress(body, surfaces(palette), style)
        body = dataclasses.replace(body, face_regions=frozen_array(regions, np.int8))
        return cls(name=name, gender=float(gender), seed=int(seed), body=body, palette=palette,
                   hair_style=style, garments=garments)

    @classmethod
    def from_asset(cls, name: str, gender: float, seed: int, path: Path, joint_map: dict | None = None) -> "Character":
        """Return a character whose body is a user's rigged file fitted to our skeleton.

        Parameters
        ----------
        path : Path
            A ``.glb``/``.gltf``, ``.usd(a|c)`` or ``.fbx`` skinned humanoid.
        joint_map : dict[str, str], optional
            Our short joint name -> the rig's joint name, for joints the naming conventions miss.

        The body keeps the file's mesh and materials (no hair or garments are added); our
        seeded body of ``gender`` and ``seed`` is the template of joints, rest orientations
        and collision proxy (``pipeline.cast.own_body.fit_own_body``).
        """
        from pipeline.cast.own_body import fit_own_body
        from pipeline.cast.rigged_asset import read_rigged_asset

        asset = read_rigged_asset(Path(path))
        body = fit_own_body(asset, build_body(gender, seed), gender, seed, joint_map)
        parts, used = [], set()
        for index, material in enumerate(asset.materials):
            faces = np.flatnonzero(asset.face_materials == index).astype(np.int32)
            if not len(faces):
                continue
            prim_name = re.sub(r"\W", "_", material.name) or "Material"
            prim_name = prim_name if prim_name[0].isalpha() else f"M_{prim_name}"
            while prim_name in used:
                prim_name += "_"
            used.add(prim_name)
            parts.append((Surface(prim_name, material.colour, float(np.clip(material.roughness, 0.0, 1.0))), faces))
        return cls(name=name, gender=float(gender), seed=int(seed), body=body, palette={}, hair_style=None,
                   garments=(), body_parts=tuple(parts))
