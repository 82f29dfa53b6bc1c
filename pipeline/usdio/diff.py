"""Compare two composed stages, flattened, with a numeric tolerance (like ``usddiff``).

Asset paths are compared relative to each stage's own folder, so a shot built in two
places compares equal. Floats (scalars, vectors, matrices, arrays, time samples) match
when ``|a - b| <= tolerance`` element-wise.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pxr import Sdf

from pipeline.usdio.open import open_stage


@dataclass(frozen=True)
class Difference:
    """One difference: where, what kind, and a readable description."""

    path: str
    kind: str
    detail: str

    def to_json(self) -> dict:
        return {"path": self.path, "kind": self.kind, "detail": self.detail}

    def __str__(self) -> str:
        return f"{self.path}: {self.kind}: {self.detail}"


def flatten(path: Path | str) -> Sdf.Layer:
    """Return the composed stage of ``path`` flattened into one anonymous layer."""
    return open_stage(path).Flatten()


def _normalise(value, root: str):
    if isinstance(value, Sdf.AssetPath):
        text = value.resolvedPath or value.path
        return ("asset", text.replace(root, "$ROOT") if text and root else text or "")
    if isinstance(value, Sdf.AssetPathArray):
        return tuple(_normalise(v, root) for v in value)
    if isinstance(value, (str, bool, Sdf.Path)) or value is None:
        return value
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return value
    return array


def _values_differ(a, b, tolerance: float) -> str | None:
    if isinstance(a, np.ndarray) and isinstance(b, np.ndarray):
        if a.shape != b.shape:
            return f"shape {a.shape} != {b.shape}"
        if a.size == 0:
            return None
        error = float(np.nanmax(np.abs(a - b))) if a.size else 0.0
        if error > tolerance or np.isnan(a).any() != np.isnan(b).any():
            return f"max abs difference {error:.3g} > {tolerance:g}"
        return None
    if type(a) is not type(b) or a != b:
        return f"{_short(a)} != {_short(b)}"
    return None


def _short(value) -> str:
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) <= 80 else text[:77] + "..."


def _compare_property(path: str, a: Sdf.PropertySpec, b: Sdf.PropertySpec, roots, tol, out) -> None:
    if isinstance(a, Sdf.AttributeSpec) and isinstance(b, Sdf.AttributeSpec):
        if a.typeName != b.typeName:
            out.append(Difference(path, "type", f"{a.typeName} != {b.typeName}"))
            return
        detail = _values_differ(_normalise(a.default, roots[0]), _normalise(b.default, roots[1]), tol)
        if detail:
            out.append(Difference(path, "value", detail))
        times_a, times_b = a.layer.ListTimeSamplesForPath(a.path), b.layer.ListTimeSamplesForPath(b.path)
        if list(times_a) != list(times_b):
            out.append(Difference(path, "time samples", f"{len(times_a)} times != {len(times_b)} times"))
            return
        for time in times_a:
            detail = _values_differ(_normalise(a.layer.QueryTimeSample(a.path, time), roots[0]),
                                    _normalise(b.layer.QueryTimeSample(b.path, time), roots[1]), tol)
            if detail:
                out.append(Difference(path, f"value at time {time:g}", detail))
                return
    elif isinstance(a, Sdf.RelationshipSpec) and isinstance(b, Sdf.RelationshipSpec):
        targets_a, targets_b = list(a.targetPathList.GetAddedOrExplicitItems()), list(
            b.targetPathList.GetAddedOrExplicitItems())
        if targets_a != targets_b:
            out.append(Difference(path, "targets", f"{targets_a} != {targets_b}"))
    else:
        out.append(Difference(path, "kind", "attribute in one, relationship in the other"))


def diff_layers(a: Sdf.Layer, b: Sdf.Layer, tolerance: float = 1e-5,
                roots: tuple[str, str] = ("", "")) -> list[Difference]:
    """Return the differences between two (flattened) layers."""
    out: list[Difference] = []
    for key in ("upAxis", "metersPerUnit", "timeCodesPerSecond", "startTimeCode", "endTimeCode",
                "defaultPrim"):
        va = a.pseudoRoot.GetInfo(key) if a.pseudoRoot.HasInfo(key) else None
        vb = b.pseudoRoot.GetInfo(key) if b.pseudoRoot.HasInfo(key) else None
        if va != vb:
            out.append(Difference("/", "stage metadata", f"{key}: {va!r} != {vb!r}"))

    def specs(layer):
        found = {}
        # Relationship target paths are compared through their relationship.
        layer.Traverse(Sdf.Path.absoluteRootPath,
                       lambda p: p.IsTargetPath() or found.__setitem__(p, layer.GetObjectAtPath(p)))
        return found

    specs_a, specs_b = specs(a), specs(b)
    for path in sorted(set(specs_a) | set(specs_b), key=str):
        spec_a, spec_b = specs_a.get(path), specs_b.get(path)
        if spec_a is None or spec_b is None:
            out.append(Difference(str(path), "only in " + ("second" if spec_a is None else "first"), ""))
        elif isinstance(spec_a, Sdf.PrimSpec) and isinstance(spec_b, Sdf.PrimSpec):
            if spec_a.typeName != spec_b.typeName:
                out.append(Difference(str(path), "type", f"{spec_a.typeName} != {spec_b.typeName}"))
            schemas_a, schemas_b = (list(s.GetInfo("apiSchemas").GetAddedOrExplicitItems())
                                    if s.HasInfo("apiSchemas") else [] for s in (spec_a, spec_b))
            if schemas_a != schemas_b:
                out.append(Difference(str(path), "apiSchemas", f"{schemas_a} != {schemas_b}"))
            references_a, references_b = ([_normalise(Sdf.AssetPath(r.assetPath), root) + (str(r.primPath),)
                                           for r in s.referenceList.GetAddedOrExplicitItems()]
                                          for s, root in zip((spec_a, spec_b), roots))
            if references_a != references_b:
                out.append(Difference(str(path), "references", f"{references_a} != {references_b}"))
        elif isinstance(spec_a, Sdf.PropertySpec) and isinstance(spec_b, Sdf.PropertySpec):
            _compare_property(str(path), spec_a, spec_b, roots, tolerance, out)
    return out


def diff_files(a: Path | str, b: Path | str, tolerance: float = 1e-5) -> list[Difference]:
    """Return the differences between two USD files' flattened composed stages."""
    roots = tuple(str(Path(p).resolve().parent) for p in (a, b))
    return diff_layers(flatten(a), flatten(b), tolerance, roots)
