"""What muting layers changes: the composed shot with them muted, compared with the whole stack.

Found by comparing composed values, not by reading what a layer says it did, so it holds for
any layer (a user's override included): order timings, every character's joint rotations and
root per frame (told apart as hand poses or body motion), visibility and the camera's cuts.
"""
from __future__ import annotations

import numpy as np
from pxr import Usd, UsdGeom, UsdSkel

from pipeline.augment.hands import FINGERS
from pipeline.usdio.skel import CAST_PATH, read_animation

#: A joint rotation differing by more than this counts as changed, degrees ...
ANGLE_DEG = 0.5
#: ... and a root by more than this, metres.
ROOT_M = 0.001


def spans(frames: np.ndarray) -> list[list[int]]:
    """Return sorted integer frames (n,) as inclusive runs ``[[first, last], ...]``."""
    if not len(frames):
        return []
    breaks = np.flatnonzero(np.diff(frames) > 1)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(frames) - 1]])
    return [[int(frames[s]), int(frames[e])] for s, e in zip(starts, ends)]


def _span_text(runs: list[list[int]]) -> str:
    shown = ", ".join(f"{a}-{b}" if a != b else f"{a}" for a, b in runs[:4])
    return shown + (f" and {len(runs) - 4} more" if len(runs) > 4 else "")


def order_changes(full: dict, muted: dict) -> list[dict]:
    """Return one row per order whose frames differ between two ``read_orders`` documents."""
    rows = []
    for name, orders in full["characters"].items():
        for index, (before, after) in enumerate(zip(orders, muted["characters"].get(name, []))):
            old = (before.get("startFrame"), before.get("endFrame"))
            new = (after.get("startFrame"), after.get("endFrame"))
            if old != new:
                rows.append({"kind": "orders", "character": name, "order": index, "frames": None,
                             "text": f"{name} {index:02d} {before['kind']} re-timed: "
                                     f"{_frames_text(old)} -> {_frames_text(new)}"})
    return rows


def _frames_text(frames) -> str:
    return "not played" if frames[0] is None or frames[0] < 0 else f"{frames[0]:g}-{frames[1]:g}"


def _joint_names(stage: Usd.Stage, name: str) -> list[str]:
    joints = UsdSkel.Skeleton(stage.GetPrimAtPath(f"{CAST_PATH}/{name}/Skel")).GetJointsAttr().Get()
    return [str(joint).rsplit("/", 1)[-1] for joint in joints]


def animation_changes(full: Usd.Stage, muted: Usd.Stage, name: str) -> list[dict]:
    """Return what differs in one character's composed animation: hand poses and body motion,
    each with the frames it differs on."""
    rotations, root, times = read_animation(full, name)
    muted_rotations, muted_root, muted_times = read_animation(muted, name)
    if np.isnan(times[0]):
        return []
    if np.isnan(muted_times[0]):
        return [{"kind": "motion", "character": name, "frames": [[int(times[0]), int(times[-1])]],
                 "text": f"{name}: no animation at all (the rest pose)"}]
    frames = min(len(times), len(muted_times))
    dot = np.abs(np.sum(rotations[:frames] * muted_rotations[:frames], axis=-1)).clip(0.0, 1.0)
    changed = np.degrees(2.0 * np.arccos(dot)) > ANGLE_DEG  # (T, J)
    moved = np.linalg.norm(root[:frames] - muted_root[:frames], axis=-1) > ROOT_M
    is_finger = np.array([any(finger in joint for finger in FINGERS) for joint in _joint_names(full, name)])
    rows = []
    for kind, mask, what in (("hands", changed[:, is_finger].any(axis=1), "hand poses change"),
                             ("motion", changed[:, ~is_finger].any(axis=1) | moved, "body motion changes")):
        runs = spans(times[:frames][mask].astype(int))
        if runs:
            rows.append({"kind": kind, "character": name, "frames": runs,
                         "text": f"{name}: {what} on frames {_span_text(runs)}"})
    if len(times) != len(muted_times):
        rows.append({"kind": "motion", "character": name, "frames": None,
                     "text": f"{name}: {len(muted_times)} animated frames instead of {len(times)}"})
    return rows


def visibility_changes(full: Usd.Stage, muted: Usd.Stage, name: str) -> list[dict]:
    """Return a row when a character's visibility over time differs (e.g. a leave that hides it)."""
    path = f"{CAST_PATH}/{name}"
    samples = [UsdGeom.Imageable(stage.GetPrimAtPath(path)).GetVisibilityAttr() for stage in (full, muted)]
    values = [[(t, attribute.Get(t)) for t in attribute.GetTimeSamples()] or [attribute.Get()]
              for attribute in samples]
    if values[0] == values[1]:
        return []
    return [{"kind": "visibility", "character": name, "frames": None, "text": f"{name}: visibility over time differs"}]


def camera_changes(full: Usd.Stage, muted: Usd.Stage) -> list[dict]:
    """Return a row when the live camera's cut list differs."""
    cuts = []
    for stage in (full, muted):
        cameras = stage.GetPrimAtPath("/Shot/Cameras")
        attribute = cameras.GetAttribute("crafter:shots") if cameras else None
        cuts.append(list(attribute.Get() or []) if attribute else [])
    if cuts[0] == cuts[1]:
        return []
    return [{"kind": "camera", "character": None, "frames": None,
             "text": f"camera cuts: {len(cuts[0])} -> {len(cuts[1])} "
                     f"({', '.join(cuts[1][:3]) or 'none: the renderer frames the wide master'})"}]


def layer_changes(full: Usd.Stage, muted: Usd.Stage, full_orders: dict, muted_orders: dict) -> list[dict]:
    """Return every difference the muting makes, as rows ``{kind, character, frames, text}``.

    ``kind`` is ``orders`` (re-timed), ``hands`` (finger joints), ``motion`` (any other joint or
    the root), ``visibility`` or ``camera``; ``frames`` the inclusive frame runs where it differs
    (None for a whole-shot difference).
    """
    rows = order_changes(full_orders, muted_orders)
    cast = full.GetPrimAtPath(CAST_PATH)
    for name in sorted(child.GetName() for child in (cast.GetChildren() if cast else [])
                       if child.IsA(UsdSkel.Root)):
        rows += animation_changes(full, muted, name) + visibility_changes(full, muted, name)
    return rows + camera_changes(full, muted)
