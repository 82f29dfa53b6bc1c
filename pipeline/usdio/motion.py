"""Motion clips as standalone SkelAnimation layers, and a character's raw timeline that
sequences them onto ``/Shot/Cast/<Char>/Anim`` with USD value clips (DESIGN §2).

Each clip layer holds ``def SkelAnimation "Anim"`` (its default prim) with time samples
at the shot's own frames, so a clip opened alone is a valid SkelAnimation and the value
clip ``times`` mapping is the identity.
"""

from __future__ import annotations

from pxr import Sdf, Vt

from pipeline.usdio.skel import write_animation

CLIP_PRIM = "/Anim"


def clip_layer(body, rotations, root, first_frame: int, fps: float) -> Sdf.Layer:
    """Return an anonymous ``.usdc`` layer holding one SkelAnimation clip.

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
        Local joint rotations (w, x, y, z).
    root : (T, 3) float
        Root joint world position, metres.
    first_frame : int
        Shot frame of the clip's first sample.
    fps : float
    """
    layer = Sdf.Layer.CreateAnonymous(".usdc")
    layer.defaultPrim = CLIP_PRIM.strip("/")
    layer.startTimeCode, layer.endTimeCode = first_frame, first_frame + len(root) - 1
    layer.timeCodesPerSecond = layer.framesPerSecond = fps
    write_animation(layer, CLIP_PRIM, body.joint_paths, rotations, root,
                    [first_frame + k for k in range(len(root))], body.rest_local_translations, define=True)
    return layer


def timeline_layer(anim_path: str, clips: list[tuple[str, int, int]], fps: float) -> Sdf.Layer:
    """Return an anonymous ``.usda`` layer sequencing clip files on ``anim_path`` with value clips.

    Parameters
    ----------
    anim_path : str
        ``/Shot/Cast/<Char>/Anim``.
    clips : list of (asset path, first frame, last frame)
        Asset paths relative to where the timeline layer will be saved.
    fps : float
    """
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.startTimeCode, layer.endTimeCode = clips[0][1], clips[-1][2]
    layer.timeCodesPerSecond = layer.framesPerSecond = fps
    # Authored through Sdf: a stage on this anonymous layer would try, and fail, to open
    # the clip files, whose relative paths resolve only once the layer is saved.
    first, last = float(clips[0][1]), float(clips[-1][2])
    Sdf.CreatePrimInLayer(layer, anim_path).SetInfo("clips", {"default": {
        "assetPaths": Sdf.AssetPathArray([Sdf.AssetPath(path) for path, _, _ in clips]),
        "primPath": CLIP_PRIM,
        "active": Vt.Vec2dArray([(float(start), float(k)) for k, (_, start, _) in enumerate(clips)]),
        "times": Vt.Vec2dArray([(first, first), (last, last)]),
    }})
    return layer
