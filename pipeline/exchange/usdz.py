"""USDZ: the exchange layer packaged with every file it uses, for viewers that take USDZ.

Packaged with ``UsdUtils.CreateNewARKitUsdzPackage`` (one flattened root layer, textures
beside it, as AR Quick Look wants), then checked by every ``UsdValidation`` validator —
the usdz ones (package encapsulation, file extensions, root package) included. usd-core
26.11 no longer ships ``UsdUtils.ComplianceChecker``; these validators replace it.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

from pxr import Sdf, UsdUtils

from pipeline.check import usd_validation
from pipeline.exchange.rig import ExportError
from pipeline.usdio.atomic import replacing
from pipeline.usdio.open import open_stage


def write_usdz(layer: Sdf.Layer, target: Path) -> tuple[Path, list[str], list[str]]:
    """Package ``layer`` as ``target`` atomically; return (path, validation errors, warnings).

    Parameters
    ----------
    layer : Sdf.Layer
        A flat layer (:func:`pipeline.exchange.stage.exchange_layer`); its asset paths
        must resolve from anywhere (absolute), as a flattened stage's do.
    target : Path
        A ``.usdz`` file.
    """
    target = Path(target)
    with tempfile.TemporaryDirectory(prefix="crafter-usdz-") as folder:
        root = Path(folder) / f"{target.stem}.usdc"
        if not layer.Export(str(root)):
            raise OSError(f"USD could not write {root}")
        with replacing(target) as temp:
            if not UsdUtils.CreateNewARKitUsdzPackage(Sdf.AssetPath(str(root)), str(temp)):
                raise ExportError("USD could not package the shot as USDZ", str(target))
    errors, warnings = usd_validation(open_stage(target))
    return target, errors, warnings
