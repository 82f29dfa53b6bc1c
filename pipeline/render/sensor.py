"""USD cameras -> Mitsuba ``perspective`` sensors, choosing the live camera per frame.

Choice (``camera_at``): an explicit camera path; else the ``/Shot/Cameras`` edit list, the
string attribute ``crafter:liveCamera`` on ``/Shot/Cameras`` whose (held, time-sampled) value
names the live camera (a child name of ``/Shot/Cameras`` or an absolute prim path); else the
first ``UsdGeom.Camera`` in the stage; else an automatic wide master (``wide_master``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom

from pipeline.errors import RenderError

CAMERAS_PATH = Sdf.Path("/Shot/Cameras")
LIVE_CAMERA_ATTR = "crafter:liveCamera"
WIDE_MASTER = "wide_master"
WIDE_MASTER_FOV_DEG = 75.0
EYE_HEIGHT_M = 1.6
CORNER_INSET_M = 0.35
NEAR_OBJECT_M = 1.2
#: The wide master's lens keeps this far (m) from any object it would stand in, stepping in from the
#: corner up to this many times.
LENS_CLEAR_M = 0.15
CORNER_STEPS = 5
# Mitsuba's camera looks along local +Z with +X to the left; USD's looks along -Z, +X right.
_USD_TO_MITSUBA_CAMERA = np.diag([-1.0, 1.0, -1.0, 1.0])


@dataclass(frozen=True)
class View:
    """A camera at one time.

    Attributes
    ----------
    name : str
        The camera prim path, or ``"wide_master"`` for the automatic framing.
    to_world : (4, 4) float64
        USD-camera-to-world transform (column vectors; looks along -Z, +Y up), metres.
    fov_x_deg : float
        Horizontal field of view in degrees (the image fits the horizontal aperture).
    clip : tuple of 2 float
        Near and far clipping distances in metres.
    """

    name: str
    to_world: np.ndarray
    fov_x_deg: float
    clip: tuple

    def mitsuba_to_world(self) -> np.ndarray:
        """Return the Mitsuba sensor's to_world, (4, 4) float64."""
        return self.to_world @ _USD_TO_MITSUBA_CAMERA


def camera_view(prim: Usd.Prim, time: Usd.TimeCode) -> View:
    """Return the View of a ``UsdGeom.Camera`` prim at ``time``.

    Raises
    ------
    RenderError
        The prim is not a Camera, or its focal length or horizontal aperture is not positive.
    """
    if not prim.IsValid() or not prim.IsA(UsdGeom.Camera):
        raise RenderError("expected a UsdGeom.Camera prim; pass --camera with a camera's path "
                          "(e.g. /Shot/Cameras/Wide)", where=str(prim.GetPath()))
    camera = UsdGeom.Camera(prim).GetCamera(time)
    if camera.focalLength <= 0 or camera.horizontalAperture <= 0:
        raise RenderError(f"focal length {camera.focalLength} and horizontal aperture "
                          f"{camera.horizontalAperture} must be positive; fix the camera",
                          where=str(prim.GetPath()))
    fov = camera.GetFieldOfView(Gf.Camera.FOVHorizontal)
    clip = (float(camera.clippingRange.min), float(camera.clippingRange.max))
    matrix = np.array(camera.transform, dtype=np.float64).T
    return View(str(prim.GetPath()), matrix, float(fov), clip)


def look_at(eye: np.ndarray, target: np.ndarray, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Return a USD-camera-to-world matrix, (4, 4) float64, at ``eye`` looking at ``target``."""
    forward = np.asarray(target, float) - np.asarray(eye, float)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1], matrix[:3, 2], matrix[:3, 3] = right, true_up, -forward, eye
    return matrix


def _renderable_boxes(stage: Usd.Stage, time: Usd.TimeCode) -> list[np.ndarray]:
    """Return world boxes, each (2, 3) float64, of the scene's top renderable objects."""
    cache = UsdGeom.BBoxCache(time, [UsdGeom.Tokens.default_, UsdGeom.Tokens.render])
    scene = stage.GetPrimAtPath("/Shot/Scene")
    parents = [scene] if scene else [stage.GetPseudoRoot()]
    boxes = []
    for parent in parents:
        children = [c for c in parent.GetChildren() if c.IsA(UsdGeom.Imageable)] or [parent]
        for child in children:
            box = cache.ComputeWorldBound(child).ComputeAlignedRange()
            if not box.IsEmpty():
                boxes.append(np.array([box.GetMin(), box.GetMax()], dtype=np.float64))
    return boxes


def _xy_distance(point: np.ndarray, box: np.ndarray) -> float:
    """Return the horizontal distance (m) from ``point`` (3,) to a (2, 3) box."""
    gap = np.maximum(np.maximum(box[0, :2] - point[:2], point[:2] - box[1, :2]), 0.0)
    return float(np.linalg.norm(gap))


def _clear_eye(eye: np.ndarray, target: np.ndarray, solids: list[np.ndarray]) -> np.ndarray:
    """Return ``eye`` (3,), moved towards ``target`` in ``CORNER_INSET_M`` steps until no object holds it.

    An object of ``solids`` (boxes (2, 3)) holds the lens when the lens is over its footprint (grown
    by ``LENS_CLEAR_M``) and below its top: a floor lamp or a wardrobe in the corner. After
    ``CORNER_STEPS`` steps the first ``eye`` is kept.
    """
    towards = (target - eye)[:2] / max(float(np.linalg.norm((target - eye)[:2])), 1e-9)
    for step in range(CORNER_STEPS):
        moved = eye.copy()
        moved[:2] += towards * CORNER_INSET_M * step
        if not any(_xy_distance(moved, b) < LENS_CLEAR_M and moved[2] < b[1, 2] for b in solids):
            return moved
    return eye


def wide_master(stage: Usd.Stage, time: Usd.TimeCode) -> View:
    """Return an automatic wide framing of the stage's renderable bounds.

    A room (footprint at least 3 x 3 m and 2 m high) is seen from an inside corner at eye height,
    with the most object centres in view, less three per object within 1.2 m of the lens. The
    corners are those of the widest object (the floor), not of everything (a door swung out through
    the wall would put the lens outside), stepped in towards the middle while an object stands
    there (:func:`_clear_eye`). A smaller scene is seen from outside, from a raised corner
    direction at the distance that fits its bounding sphere.

    Raises
    ------
    RenderError
        Nothing in the stage has renderable bounds.
    """
    boxes = _renderable_boxes(stage, time)
    if not boxes:
        raise RenderError("nothing renderable to frame; the stage has no meshes (build the "
                          "scene first: crafter-stage build SHOT)", where=str(stage.GetRootLayer().identifier))
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    size = hi - lo
    centre = (lo + hi) / 2
    half_fov = math.radians(WIDE_MASTER_FOV_DEG) / 2
    if min(size[0], size[1]) >= 3.0 and size[2] >= 2.0:
        widest = max(boxes, key=lambda b: float(np.prod(b[1, :2] - b[0, :2])))
        inner_lo, inner_hi = np.maximum(lo, widest[0]), np.minimum(hi, widest[1])
        eye_z = lo[2] + min(EYE_HEIGHT_M, 0.8 * size[2])
        target = np.array([centre[0], centre[1], lo[2] + min(1.0, 0.5 * size[2])])
        centres = np.array([(b[0] + b[1]) / 2 for b in boxes])
        # Objects whose footprint covers a quarter of the scene's or more (a floor, a room shell) hold no lens.
        solids = [b for b in boxes if float(np.prod(b[1, :2] - b[0, :2])) < 0.25 * float(size[0] * size[1])]
        best, best_score = None, None
        for cx in (inner_lo[0] + CORNER_INSET_M, inner_hi[0] - CORNER_INSET_M):
            for cy in (inner_lo[1] + CORNER_INSET_M, inner_hi[1] - CORNER_INSET_M):
                eye = _clear_eye(np.array([cx, cy, eye_z]), target, solids)
                forward = (target - eye)[:2] / np.linalg.norm((target - eye)[:2])
                offsets = centres[:, :2] - eye[:2]
                distances = np.linalg.norm(offsets, axis=1)
                cosines = offsets @ forward / np.maximum(distances, 1e-9)
                # Objects right by the lens would fill the frame: they cost more than they add.
                near = np.array([_xy_distance(eye, b) < NEAR_OBJECT_M for b in boxes])
                seen = (cosines > math.cos(half_fov)) & (distances > NEAR_OBJECT_M)
                score = int(np.sum(seen & ~near)) - 3 * int(np.sum(near))
                if best_score is None or score > best_score:
                    best, best_score = eye, score
        eye = best
    else:
        radius = max(float(np.linalg.norm(size)) / 2, 1e-3)
        direction = np.array([-1.0, -1.0, 0.6]) / np.linalg.norm([-1.0, -1.0, 0.6])
        eye = centre + direction * radius / math.sin(half_fov * 0.9)
        target = centre
    distance = float(np.linalg.norm(target - eye))
    far = distance + float(np.linalg.norm(size)) * 2 + 10.0
    return View(WIDE_MASTER, look_at(eye, target), WIDE_MASTER_FOV_DEG, (0.01, far))


def _first_camera(stage: Usd.Stage) -> Usd.Prim | None:
    for prim in Usd.PrimRange(stage.GetPseudoRoot(), Usd.TraverseInstanceProxies()):
        if prim.IsA(UsdGeom.Camera):
            return prim
    return None


def live_camera_path(stage: Usd.Stage, time: Usd.TimeCode) -> str | None:
    """Return the camera prim path that is live at ``time``, or ``None`` for the wide master.

    Raises
    ------
    RenderError
        The ``/Shot/Cameras`` edit list names a prim that is not a Camera.
    """
    cameras = stage.GetPrimAtPath(CAMERAS_PATH)
    attribute = cameras.GetAttribute(LIVE_CAMERA_ATTR) if cameras else None
    if attribute and attribute.HasValue():
        name = str(attribute.Get(time))
        path = Sdf.Path(name) if name.startswith("/") else CAMERAS_PATH.AppendChild(name)
        if not stage.GetPrimAtPath(path).IsA(UsdGeom.Camera):
            raise RenderError(f"edit list names {name!r}, which is not a Camera; expected a "
                              f"child of {CAMERAS_PATH} or a camera's absolute path",
                              where=f"{CAMERAS_PATH}.{LIVE_CAMERA_ATTR}")
        return str(path)
    first = _first_camera(stage)
    return str(first.GetPath()) if first else None


def camera_at(stage: Usd.Stage, time: Usd.TimeCode, camera: str | None = None) -> View:
    """Return the View to render at ``time``: ``camera`` if given, else the live camera.

    Parameters
    ----------
    stage : Usd.Stage
    time : Usd.TimeCode
    camera : str, optional
        A Camera prim path, or ``"wide_master"`` for the automatic framing.
    """
    if camera == WIDE_MASTER:
        return wide_master(stage, time)
    path = camera or live_camera_path(stage, time)
    if path is None:
        return wide_master(stage, time)
    prim = stage.GetPrimAtPath(path) if Sdf.Path.IsValidPathString(path) else Usd.Prim()
    if not prim:
        raise RenderError("no such camera prim; expected a UsdGeom.Camera path such as "
                          "/Shot/Cameras/Wide, or wide_master", where=path)
    return camera_view(prim, time)
