"""Open USD files with errors a user can act on instead of pxr tracebacks."""
from __future__ import annotations

from pathlib import Path

from pxr import Sdf, Tf, Usd

from pipeline.errors import CrafterError


def _reason(error: Exception) -> str:
    text = str(error).strip().splitlines()[-1].strip()
    return text.split(" : ", 1)[-1].strip("'")


def open_layer(path: Path | str, reload: bool = True) -> Sdf.Layer:
    """Return the layer at ``path`` (fresh from disk when ``reload``), or raise CrafterError."""
    path = Path(path)
    if not path.is_file():
        raise CrafterError("no such file", str(path))
    try:
        layer = Sdf.Layer.FindOrOpen(str(path))
    except Tf.ErrorException as error:
        raise CrafterError(f"not a readable USD layer ({_reason(error)}); expected .usda/.usdc/.usd",
                           str(path)) from None
    if layer is None:
        raise CrafterError("not a readable USD layer; expected .usda/.usdc/.usd", str(path))
    if reload:
        layer.Reload(force=True)
    return layer


def open_stage(path: Path | str) -> Usd.Stage:
    """Return the composed stage of the USD file at ``path``, or raise CrafterError."""
    layer = open_layer(path)
    try:
        return Usd.Stage.Open(layer)
    except Tf.ErrorException as error:
        raise CrafterError(f"cannot be composed ({_reason(error)})", str(path)) from None
