"""A sheet of cast looks, front and three-quarter, rendered in a built shot's set and light.

``python -m pipeline.cast.looks SHOT [OUT.png]`` (default ``stages/cast/looks.png``): SHOT must have
its scene and lighting built (``crafter-stage build SHOT --only scene,lighting``). Each look stands
alone on a free spot of the set (``SPOT``), seen from the audience side; the three-quarter view
turns it 35 degrees. Shown: the default cast (Jack, Amy) and two more looks that show the other
hair styles.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

#: Name -> (gender, look parameters) of the characters on the sheet.
LOOKS = {"Jack": (0.0, {}), "Amy": (1.0, {}), "Sam": (0.0, {"hair_style": "crop"}),
         "Lea": (1.0, {"hair_style": "bob"})}
#: Where a look stands in the living room (clear of the coffee table, in the key light), metres.
SPOT = (1.25, 0.3)
THREE_QUARTER_DEG = 35.0


def render_look(shot: Path, name: str, gender: float, params: dict, size=(200, 300), spp: int = 24):
    """Return (front, three-quarter) display images, each (h, w, 3) uint8, of one look.

    Parameters
    ----------
    shot : Path
        A shot whose ``shot.layers/scene.usda`` and ``lights.usda`` are built.
    name : str
    gender : float
        0 male .. 1 female.
    params : dict
        Look and body parameters (``Character.create``).
    size : tuple of 2 int
        Width, height of each view, pixels.
    spp : int
        Samples per pixel (denoised).
    """
    from pxr import Gf, Usd, UsdGeom

    from pipeline.cast.build import DEFAULT_SEED, build_cast_layer
    from pipeline.render.denoise import denoise, split_channels
    from pipeline.render.image import display_image
    from pipeline.render.translate import StageScene

    layers = Path(shot).parent / f"{Path(shot).stem}.layers"
    cast = build_cast_layer({name: gender}, DEFAULT_SEED, {name: params} if params else None)
    stage = Usd.Stage.CreateInMemory()
    stage.GetRootLayer().subLayerPaths = [cast.identifier, str(layers / "lights.usda"), str(layers / "scene.usda")]
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    root = UsdGeom.Xformable(stage.GetPrimAtPath(f"/Shot/Cast/{name}"))
    root.AddTranslateOp().Set(Gf.Vec3d(SPOT[0], SPOT[1], 0.0))
    turn = root.AddRotateZOp()
    turn.Set(0.0, 0.0)
    turn.Set(THREE_QUARTER_DEG, 1.0)
    camera = UsdGeom.Camera.Define(stage, "/Shot/LookCamera")
    camera.CreateFocalLengthAttr(40.0)
    camera.CreateHorizontalApertureAttr(24.0)
    camera.CreateVerticalApertureAttr(24.0 * size[1] / size[0])
    camera.CreateClippingRangeAttr(Gf.Vec2f(0.05, 100.0))
    eye, target = Gf.Vec3d(SPOT[0] - 0.1, SPOT[1] - 2.6, 1.15), Gf.Vec3d(SPOT[0], SPOT[1], 0.9)
    UsdGeom.Xformable(camera).AddTransformOp().Set(Gf.Matrix4d().SetLookAt(eye, target, Gf.Vec3d(0, 0, 1)).GetInverse())
    scene = StageScene(stage, 0, size, camera="/Shot/LookCamera", aovs=True)
    views = []
    for time in (0.0, 1.0):
        scene.set_time(time)
        views.append(display_image(denoise(*split_channels(scene.render(spp, seed=int(time))))))
    return views


def looks_sheet(shot: Path, looks: dict = LOOKS, size=(200, 300), spp: int = 24) -> np.ndarray:
    """Return the sheet, (H, W, 3) uint8: one column pair (front, three-quarter) per look, labelled."""
    from PIL import Image, ImageDraw

    from pipeline.cast.build import DEFAULT_SEED, cast_characters

    characters = {c.name: c for c in cast_characters({n: g for n, (g, _) in looks.items()}, DEFAULT_SEED,
                                                      {n: p for n, (_, p) in looks.items() if p})}
    label = 16
    sheet = Image.new("RGB", (2 * len(looks) * size[0], size[1] + label), (24, 24, 24))
    draw = ImageDraw.Draw(sheet)
    for column, (name, (gender, params)) in enumerate(looks.items()):
        for offset, view in enumerate(render_look(shot, name, gender, params, size, spp)):
            x = (2 * column + offset) * size[0]
            sheet.paste(Image.fromarray(view), (x, label))
        draw.text((2 * column * size[0] + 4, 2), f"{name}: {characters[name].hair_style} hair  "
                  "(front, three-quarter)", fill=(230, 230, 230))
    return np.asarray(sheet)


def main(argv=None) -> None:
    """Write the looks sheet of ``argv[0]`` (a shot with scene and lighting built) to ``argv[1]``."""
    from pipeline.render.image import write_png

    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        raise SystemExit("usage: python -m pipeline.cast.looks SHOT [OUT.png]")
    out = Path(argv[1] if len(argv) > 1 else "stages/cast/looks.png")
    write_png(out, looks_sheet(Path(argv[0])))
    print(out)


if __name__ == "__main__":
    main()
