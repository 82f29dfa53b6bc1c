"""The cast layer: every character of the shot as a UsdSkel asset (``cast.usda``)."""

import zlib

from pxr import Sdf, UsdGeom

from pipeline.cast.character import Character
from pipeline.errors import CastError
from pipeline.usdio.skel import write_character

DEFAULT_CAST = {"Jack": 0.0, "Amy": 1.0}
DEFAULT_SEED = 0


def character_seed(seed: int, name: str) -> int:
    """Return the seed of one character, from the shot seed, the module and the name."""
    return zlib.crc32(f"{int(seed)}/cast/{name}".encode()) & 0x7FFFFFFF


def _gender(name, value):
    if isinstance(value, str):
        if value not in ("male", "female"):
            raise CastError(f"gender must be 'male', 'female' or a number in [0, 1], not {value!r}", where=name)
        return 0.0 if value == "male" else 1.0
    return float(value)


def cast_characters(cast: dict, seed: int, params: dict | None = None, own: dict | None = None) -> list:
    """Return the cast's ``Character`` objects, in the order of ``cast``.

    Parameters
    ----------
    cast : dict[str, float | str]
        Character name -> gender (0 male .. 1 female, or "male"/"female").
    seed : int
        Shot seed.
    params : dict[str, dict], optional
        Per-character overrides (see ``Character.create``).
    own : dict[str, dict], optional
        Characters that bring their own rigged file: ``{"asset": path, "joint_map": {ours: theirs}}``
        (see ``Character.from_asset``); body and look overrides do not apply to them.
    """
    params, own = params or {}, own or {}
    unknown = (set(params) | set(own)) - set(cast)
    if unknown:
        raise CastError(f"parameters given for characters not in the cast: {sorted(unknown)}", where="cast")
    both = sorted(set(params) & set(own))
    if both:
        raise CastError(f"{', '.join(both)} bring their own file, so body and look parameters do not apply; "
                        "remove them from /Shot/Cast", where="cast")
    return [
        Character.from_asset(name, _gender(name, gender), character_seed(seed, name), own[name]["asset"],
                             own[name].get("joint_map"))
        if name in own else
        Character.create(name, _gender(name, gender), character_seed(seed, name), params.get(name))
        for name, gender in cast.items()
    ]


def build_cast_layer(cast: dict, seed: int, params: dict | None = None, own: dict | None = None) -> Sdf.Layer:
    """Return an anonymous layer holding ``/Shot/Cast/<Name>`` for every character.

    The layer carries the stage metadata of DESIGN §2 (Z-up, metres) so it
    validates on its own. Parameters as ``cast_characters``.
    """
    layer = Sdf.Layer.CreateAnonymous(".usda")
    from pxr import Usd

    stage = Usd.Stage.Open(layer)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetDefaultPrim(UsdGeom.Scope.Define(stage, "/Shot").GetPrim())
    UsdGeom.Scope.Define(stage, "/Shot/Cast")
    for character in cast_characters(cast, seed, params, own):
        write_character(stage, character)
    return layer
