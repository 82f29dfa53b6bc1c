"""The shot root layer: the user's file, its parameters and the paths beside it.

The user owns the root layer; ``build`` only rewrites its ``subLayers`` list and its
start/end time codes (DESIGN §1–2). Everything generated lives in ``<shot>.layers/``.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from pxr import Sdf, Usd

from pipeline.errors import CrafterError, ShotError
from pipeline.limits import check_limit
from pipeline.usdio.atomic import save_layer
from pipeline.usdio.open import open_layer

SHOT_PATH = Sdf.Path("/Shot")
GENDERS = ("male", "female")
PLOT_BACKENDS = ("offline", "llm", "brackets")
#: Values of crafter:pad: "upstream" pads short order lists with random walks.
PADS = ("none", "upstream")


def parse_cast(text: str, where: str = "--cast") -> dict[str, str]:
    """Return ``{name: gender}`` from ``"Jack:male,Amy:female"`` (empty text: no cast); an entry may
    name the character's own rigged file, ``Jack:male@jack.glb`` (see :func:`parse_cast_files`)."""
    cast: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        name, _, gender = item.partition("@")[0].partition(":")
        name, gender = name.strip(), gender.strip().lower()
        if not name.isidentifier() or gender not in GENDERS:
            raise ShotError(f"cast entry {item!r} is not Name:gender[@file] with gender male or female "
                            "(example: \"Jack:male@jack.glb,Amy:female\")", where)
        if name in cast:
            raise ShotError(f"character {name!r} is listed twice", where)
        cast[name] = gender
    return cast


def parse_cast_files(text: str, where: str = "--cast") -> dict[str, Path]:
    """Return ``{name: file}`` for the entries of ``"Jack:male@jack.glb,Amy:female"`` that name a file."""
    parse_cast(text, where)
    files = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        head, at, file = item.partition("@")
        if at:
            if not file.strip():
                raise ShotError(f"cast entry {item!r} has an empty file after @", where)
            files[head.partition(":")[0].strip()] = Path(file.strip()).resolve()
    return files


@dataclass(frozen=True)
class ShotParams:
    """Everything the modules read from the shot's ``/Shot`` prim (CrafterShotAPI)."""

    plot: str = ""
    seed: int = 0
    cast: dict[str, str] = field(default_factory=dict)
    scene_preset: str = "living_room"
    scene_asset: Path | None = None
    scene_labels: Path | None = None
    plot_backend: str = "offline"
    orders_file: Path | None = None
    fps: float = 30.0
    pad: str = "none"
    allow_closest: bool = False
    #: Characters that bring their own rigged file, and our joint -> rig joint names for them: written
    #: by ``create_shot`` on ``/Shot/Cast/<Char>``, where the cast module reads them.
    cast_files: dict[str, Path] = field(default_factory=dict)
    joint_map: dict[str, str] = field(default_factory=dict)


class Shot:
    """A shot root layer on disk.

    Parameters
    ----------
    path : Path
        The root layer, e.g. ``stages/demo/shot.usda``.
    """

    def __init__(self, path: Path | str):
        self.path = Path(path).resolve()
        if not self.path.exists():
            raise ShotError("no such shot; create one with `crafter-stage new SHOT.usda --scene living_room`",
                            str(path))
        try:
            layer = open_layer(self.path)
        except CrafterError as error:
            raise ShotError(f"{error}; a shot is a USD file written by `crafter-stage new`") from None
        self.layer = layer
        spec = layer.GetPrimAtPath(SHOT_PATH)
        if spec is None:
            raise ShotError("has no /Shot prim; create the shot with `crafter-stage new`", str(path))
        self.params = self._read_params(spec)

    @property
    def name(self) -> str:
        """The shot's name: the root layer's file stem."""
        return self.path.stem

    @property
    def layers_dir(self) -> Path:
        """The folder of generated layers, ``<shot>.layers/`` beside the root layer."""
        return self.path.with_name(self.path.stem + ".layers")

    def _user_sublayers(self) -> list[str]:
        layers_dir = self.layers_dir.name + "/"
        return [p for p in self.layer.subLayerPaths if not p.lstrip("./").startswith(layers_dir)]

    @property
    def user_layers(self) -> list[Path]:
        """The sublayers the user added (outside ``<shot>.layers/``), strongest first, as absolute paths.

        Modules read them over their input layers, so an edit a user makes over the cast
        (a rest pose, a swapped body) flows downstream.
        """
        found = []
        for entry in self._user_sublayers():
            path = (self.path.parent / entry).resolve()
            if not path.is_file():
                raise ShotError(f"the sublayer {entry} does not exist", str(self.path))
            found.append(path)
        return found

    def _read_params(self, spec: Sdf.PrimSpec) -> ShotParams:
        def value(name, default=None):
            attribute = spec.attributes.get(f"crafter:{name}")
            return default if attribute is None or attribute.default is None else attribute.default

        def asset(name):
            found = value(name)
            if found is None or not found.path:
                return None
            return (self.path.parent / found.path).resolve()

        backend = value("plotBackend", "offline")
        if backend not in PLOT_BACKENDS:
            raise ShotError(f"crafter:plotBackend is {backend!r}; expected one of {', '.join(PLOT_BACKENDS)}",
                            f"{self.path}:/Shot")
        pad = value("pad", "none")
        if pad not in PADS:
            raise ShotError(f"crafter:pad is {pad!r}; expected one of {', '.join(PADS)}", f"{self.path}:/Shot")
        check_limit("plot_characters", len(value("plot", "")), f"{self.path}:/Shot.crafter:plot")
        return ShotParams(
            plot=value("plot", ""),
            seed=int(value("seed", 0)),
            cast=parse_cast(value("cast", ""), f"{self.path}:/Shot.crafter:cast"),
            scene_preset=str(value("scenePreset", "living_room")),
            scene_asset=asset("sceneAsset"),
            scene_labels=asset("sceneLabels"),
            plot_backend=str(backend),
            orders_file=asset("ordersFile"),
            fps=float(self.layer.timeCodesPerSecond or 30.0),
            pad=str(pad),
            allow_closest=bool(value("allowClosest", False)),
        )

    def set_params(self, pad: str | None = None, allow_closest: bool | None = None) -> bool:
        """Author build-time overrides on ``/Shot`` (None leaves a parameter as it is).

        Returns True when the root layer changed (and was saved atomically); ``params``
        is re-read either way.
        """
        if pad is not None and pad not in PADS:
            raise ShotError(f"pad {pad!r} is not one of {', '.join(PADS)}", "--pad")
        stage = Usd.Stage.Open(self.layer)
        shot = stage.GetPrimAtPath(SHOT_PATH)
        changed = False
        for name, wanted in (("pad", pad), ("allowClosest", allow_closest)):
            attribute = shot.GetAttribute(f"crafter:{name}")
            if wanted is not None and attribute.Get() != wanted:
                attribute.Set(wanted)
                changed = True
        if changed:
            save_layer(self.layer, self.path)
            self.params = self._read_params(self.layer.GetPrimAtPath(SHOT_PATH))
        return changed

    def update_stack(self, managed_layers: list[Path], end_time_code: float | None) -> bool:
        """Point ``subLayers`` at the managed layers (strongest first) and set the time range.

        Sublayers the user added (outside ``<shot>.layers/``) stay first, in their order.
        Returns True when the root layer changed (and was saved atomically).
        """
        user = self._user_sublayers()
        managed = ["./" + os.path.relpath(p, self.path.parent) for p in managed_layers]
        wanted = user + managed
        changed = list(self.layer.subLayerPaths) != wanted
        if changed:
            self.layer.subLayerPaths.clear()
            for entry in wanted:
                self.layer.subLayerPaths.append(entry)
        if end_time_code is not None and (self.layer.startTimeCode != 0
                                          or self.layer.endTimeCode != end_time_code):
            self.layer.startTimeCode = 0
            self.layer.endTimeCode = end_time_code
            changed = True
        if changed:
            save_layer(self.layer, self.path)
        return changed


def create_shot(path: Path, params: ShotParams, force: bool = False) -> Path:
    """Write a new shot root layer (DESIGN §1–3) at ``path`` and return it."""
    path = Path(path)
    if path.suffix not in (".usda", ".usd", ".usdc"):
        raise ShotError("a shot must be a .usda, .usdc or .usd file", str(path))
    if path.exists() and not force:
        raise ShotError("already exists; pass --force to replace it", str(path))
    check_limit("plot_characters", len(params.plot), "the plot")
    check_limit("characters", len(params.cast), "--cast")
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.defaultPrim = "Shot"
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    layer.timeCodesPerSecond = params.fps
    layer.framesPerSecond = params.fps
    layer.startTimeCode = 0
    layer.endTimeCode = 0
    stage = Usd.Stage.Open(layer)
    shot = stage.DefinePrim(SHOT_PATH, "Scope")
    shot.ApplyAPI("CrafterShotAPI")
    shot.GetAttribute("crafter:plot").Set(params.plot)
    shot.GetAttribute("crafter:seed").Set(params.seed)
    shot.GetAttribute("crafter:cast").Set(",".join(f"{n}:{g}" for n, g in params.cast.items()))
    shot.GetAttribute("crafter:plotBackend").Set(params.plot_backend)
    if params.pad not in PADS:
        raise ShotError(f"pad {params.pad!r} is not one of {', '.join(PADS)}", "--pad")
    shot.GetAttribute("crafter:pad").Set(params.pad)
    shot.GetAttribute("crafter:allowClosest").Set(params.allow_closest)
    relative = lambda p: Sdf.AssetPath(os.path.relpath(p, path.resolve().parent))
    if params.scene_asset is not None:
        shot.GetAttribute("crafter:sceneAsset").Set(relative(params.scene_asset))
    else:
        shot.GetAttribute("crafter:scenePreset").Set(params.scene_preset)
    if params.scene_labels is not None:
        shot.GetAttribute("crafter:sceneLabels").Set(relative(params.scene_labels))
    if params.orders_file is not None:
        shot.GetAttribute("crafter:ordersFile").Set(relative(params.orders_file))
    for name, file in params.cast_files.items():
        if not Path(file).is_file():
            raise ShotError(f"the character file of {name} does not exist", str(file))
        character = stage.OverridePrim(SHOT_PATH.AppendPath(f"Cast/{name}"))
        character.CreateAttribute("crafter:asset", Sdf.ValueTypeNames.Asset).Set(relative(file))
        if params.joint_map:
            character.CreateAttribute("crafter:jointMap", Sdf.ValueTypeNames.StringArray).Set(
                [f"{ours}={theirs}" for ours, theirs in params.joint_map.items()])
    return save_layer(layer, path)
