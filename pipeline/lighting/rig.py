"""The sitcom lighting rig of a set (arrays only): soft key, fill and back lights and warm practicals.

A sitcom set is lit from the audience side, bright and soft (high key): a big soft key high on
one side of the audience, a fill from the other side at under half its strength, a back light
high behind the set that rims heads and shoulders, and warm practical lamps that read as lamps.
The audience side is where the seats face (a sofa faces the audience), else the -Y side.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Rect light radiance (UsdLux intensity, normalize off) of the key; fill and back are fractions of it.
KEY_INTENSITY = 20.0
FILL_RATIO = 0.45
BACK_RATIO = 0.7
#: Practical lamps: a warm sphere (2700 K) of this intensity and radius (metres).
PRACTICAL_INTENSITY = 60.0
PRACTICAL_RADIUS_M = 0.06
PRACTICAL_KELVIN = 2700.0
#: The rig lights aim at people: this high above the floor, metres.
TARGET_HEIGHT_M = 1.2
LAMP_LABELS = ("lamp", "floor_lamp", "desk_lamp", "table_lamp", "desklamp")


@dataclass(frozen=True)
class RigLight:
    """One light of the rig.

    Attributes
    ----------
    name : str
        Prim name under ``/Shot/Lights``.
    kind : str
        ``"rect"`` (emits along its local -Z) or ``"sphere"``.
    transform : (4, 4) float64
        Local -> world, column vectors, metres.
    intensity : float
    kelvin : float
        Colour temperature (UsdLux blackbody), K.
    size : tuple of 2 float
        Rect width, height (m), or the sphere's (radius, radius).
    """

    name: str
    kind: str
    transform: np.ndarray
    intensity: float
    kelvin: float
    size: tuple


def aim(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Return the (4, 4) transform at ``position`` whose local -Z points at ``target`` (+Y kept up)."""
    forward = np.asarray(target, float) - np.asarray(position, float)
    forward /= np.linalg.norm(forward)
    z_axis = -forward
    x_axis = np.cross([0.0, 0.0, 1.0], z_axis)
    if np.linalg.norm(x_axis) < 1e-6:
        x_axis = np.array([1.0, 0.0, 0.0])
    x_axis /= np.linalg.norm(x_axis)
    y_axis = np.cross(z_axis, x_axis)
    matrix = np.eye(4)
    matrix[:3, 0], matrix[:3, 1], matrix[:3, 2], matrix[:3, 3] = x_axis, y_axis, z_axis, position
    return matrix


def audience_direction(facings: list[np.ndarray]) -> np.ndarray:
    """Return the unit (2,) direction from the set towards the audience (the fourth wall): the
    axis direction nearest the seats' mean facing, else -Y."""
    axes = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    if facings:
        mean = np.mean([np.asarray(f, float)[:2] for f in facings], axis=0)
        if np.linalg.norm(mean) > 0.2:
            return axes[int(np.argmax(axes @ mean))]
    return axes[0]


def sitcom_rig(bounds: np.ndarray, audience: np.ndarray, lamps: list[np.ndarray]) -> list[RigLight]:
    """Return the rig lights of a set.

    Parameters
    ----------
    bounds : (2, 3) float
        Interior of the set, metres: ``[[xmin, ymin, floor], [xmax, ymax, ceiling]]``.
    audience : (2,) float
        Unit direction from the set towards the audience (``audience_direction``).
    lamps : list of (2, 3) float
        World bounds of the practical lamps; each gets a warm bulb under its top.

    Returns
    -------
    list of RigLight
        ``Key``, ``Fill``, ``Back`` and one ``Practical_<NN>`` per lamp.
    """
    lo, hi = np.asarray(bounds, float)
    centre = (lo + hi) / 2
    side = np.array([-audience[1], audience[0]])
    # Half extents of the set along the audience axis and across it.
    corners = np.array([[x, y] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])]) - centre[:2]
    depth, width = np.abs(corners @ audience).max(), np.abs(corners @ side).max()
    # Key and fill hang just under the ceiling by the audience-side wall, out of the frame of
    # cameras on that side, tilted at the set; the back light is a panel flush with the
    # ceiling upstage (in frame it reads as a ceiling light).
    ceiling = hi[2] - 0.15
    target = np.array([centre[0], centre[1], lo[2] + TARGET_HEIGHT_M])
    front = centre[:2] + audience * max(depth - 0.35, 0.0)
    back = centre[:2] - audience * max(depth - 0.35, 0.0)

    def at(xy, z):
        # Inside the set, 0.3 m from its walls.
        return np.array([*np.clip(xy, lo[:2] + 0.3, hi[:2] - 0.3), z])

    key_position = at(front + side * 0.45 * width, ceiling)
    fill_position = at(front - side * 0.45 * width, ceiling)
    back_position = at(back, hi[2] - 0.02)
    lights = [
        RigLight("Key", "rect", aim(key_position, target), KEY_INTENSITY, 5000.0, (1.6, 1.0)),
        RigLight("Fill", "rect", aim(fill_position, target), KEY_INTENSITY * FILL_RATIO, 6000.0, (1.6, 1.0)),
        RigLight("Back", "rect", aim(back_position, back_position - [0.0, 0.0, 1.0]), KEY_INTENSITY * BACK_RATIO,
                 4500.0, (2.0, 0.6)),
    ]
    for number, lamp in enumerate(lamps, start=1):
        lamp = np.asarray(lamp, float)
        bulb = np.array([(lamp[0, 0] + lamp[1, 0]) / 2, (lamp[0, 1] + lamp[1, 1]) / 2, lamp[1, 2] - 0.15])
        transform = np.eye(4)
        transform[:3, 3] = bulb
        lights.append(RigLight(f"Practical_{number:02d}", "sphere", transform, PRACTICAL_INTENSITY,
                               PRACTICAL_KELVIN, (PRACTICAL_RADIUS_M, PRACTICAL_RADIUS_M)))
    return lights
