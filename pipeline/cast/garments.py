"""Hair, eyes, brows and clothes generated from the body mesh, skinned like it (numpy only).

anny ships a bare body, so a character's look is geometry made from that body at rest:

- **garments** (top, trousers, shoes): offset shells over the body faces of one clothing region
  (``pipeline.body.regions``), smoothed (Taubin) so the cloth hides anatomy, never closer to the
  skin than a minimum offset, each shell vertex skinned with the weights of the body vertex it
  grew from;
- **hair**: a cap sculpted from the head vertices above a per-style hairline, pushed out along
  the head's normals (a bob hangs straight down from the widest part of the head), rigid on the
  ``Head`` joint; a ponytail is a tapered tube behind the crown;
- **eyes**: an eyeball sphere in each of anny's eye cavities (sclera, iris, pupil as rings around
  the forward axis) and a brow strip laid on the skin above it, rigid on ``Head``.

Frame: the body's rest frame (Z-up, metres, faces -Y, +X is its left).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pipeline.body.normals import vertex_normals
from pipeline.body.regions import HAIR, SHIRT, SHOES, SKIN, TROUSERS

#: anny-topology vertices of the left and right eye cavities (where anny's COCO eye keypoints
#: put nearly all their weight): the eyeballs sit in these pockets.
EYE_CAVITY_VERTICES = {"left": range(13574, 13646), "right": range(13646, 13718)}
HAIR_STYLES = ("crop", "short", "bob", "ponytail")
#: The garments' prim names under a character's SkelRoot, in the order ``dress`` returns them.
GARMENT_NAMES = ("Hair", "Brows", "Eyes", "Top", "Bottom", "Shoes")
#: Chance of each style (``HAIR_STYLES`` order) for a male (gender 0) and a female (gender 1) cast member.
HAIR_STYLE_ODDS = {0.0: (0.45, 0.4, 0.1, 0.05), 1.0: (0.0, 0.2, 0.45, 0.35)}
IRIS_RADIUS_M = 0.0058
PUPIL_RADIUS_M = 0.0025
_SPHERE_RINGS, _SPHERE_SEGMENTS = 14, 20


@dataclasses.dataclass(frozen=True)
class Surface:
    """A UsdPreviewSurface look: ``Looks/<name>`` with a colour (linear RGB in [0, 1]),
    ``roughness`` in [0, 1] and an optional ``clearcoat`` weight (wet eyes, glossy hair)."""

    name: str
    colour: tuple
    roughness: float
    clearcoat: float = 0.0


@dataclasses.dataclass(frozen=True, eq=False)
class Garment:
    """One skinned mesh of a character's look.

    Attributes
    ----------
    name : str
        Prim name under the SkelRoot (``Hair``, ``Top``, ...).
    points : (n, 3) float32
        Rest positions, metres, in the body's frame.
    faces : (m, 3) int32
        Triangles, counter-clockwise seen from outside.
    skin_indices, skin_weights : (n, k) int32, (n, k) float32
        Joint influences per point (weights sum to 1).
    parts : tuple of (Surface, (f,) int32)
        A partition of the faces by look.
    """

    name: str
    points: np.ndarray
    faces: np.ndarray
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    parts: tuple


@dataclasses.dataclass(frozen=True)
class _Head:
    centre: np.ndarray      # (3,) middle of the skull, metres
    joint_z: float          # Head joint height
    top_z: float            # crown height
    front_y: float          # y of the eye cavities (the face plane)
    back_y: float           # y of the back of the head
    head_index: int         # the Head joint


def _neighbour_mean(points, faces):
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    both = np.concatenate([edges, edges[:, ::-1]])
    degree = np.bincount(both[:, 0], minlength=len(points)).astype(np.float64)
    degree[degree == 0] = 1.0

    def mean(values):
        return np.stack([np.bincount(both[:, 0], values[both[:, 1], k], len(points))
                         for k in range(3)], axis=1) / degree[:, None]
    return mean


def _taubin(points, faces, iterations, rest, normals, min_offset):
    """Return ``points`` smoothed without shrinking (Taubin lambda/mu), kept ``min_offset`` metres
    outside the skin (``rest`` positions, ``normals`` unit (n, 3))."""
    mean = _neighbour_mean(points, faces)
    points = points.astype(np.float64)
    for _ in range(iterations):
        for factor in (0.5, -0.53):
            points = points + factor * (mean(points) - points)
        outside = np.einsum("ij,ij->i", points - rest, normals)
        points += np.maximum(min_offset - outside, 0.0)[:, None] * normals
    return points


def _sub_mesh(faces, face_mask):
    chosen = faces[face_mask]
    used, local = np.unique(chosen, return_inverse=True)
    return used, local.reshape(-1, 3).astype(np.int32)


def shell(body, normals, face_mask, offset_m, min_offset_m, iterations, surface, name, floor_m=None):
    """Return a garment: the body faces in ``face_mask`` pushed ``offset_m`` out and smoothed.

    Parameters
    ----------
    body : BodyModel
    normals : (V, 3) float32
        Unit rest vertex normals of the body.
    face_mask : (F,) bool
        Body faces the garment covers.
    offset_m, min_offset_m : float
        Offset along the normals before smoothing, and the least offset after it, metres.
    iterations : int
        Taubin smoothing passes (more: looser cloth).
    surface : Surface
    name : str
    floor_m : float, optional
        No point below this height (shoe soles stay on the rest floor), metres.
    """
    used, faces = _sub_mesh(body.faces, face_mask)
    rest = body.rest_vertices[used].astype(np.float64)
    points = _taubin(rest + offset_m * normals[used], faces, iterations, rest, normals[used], min_offset_m)
    if floor_m is not None:
        points[:, 2] = np.maximum(points[:, 2], floor_m)
    return Garment(name, points.astype(np.float32), faces, body.skin_indices[used], body.skin_weights[used],
                   ((surface, np.arange(len(faces), dtype=np.int32)),))


def _rigid(count, joint):
    return np.full((count, 1), joint, dtype=np.int32), np.ones((count, 1), dtype=np.float32)


def _head(body):
    dominant = body.skin_indices[np.arange(len(body.skin_indices)), np.argmax(body.skin_weights, axis=1)]
    head_index = body.joint_index("Head")
    head = body.rest_vertices[dominant == head_index].astype(np.float64)
    joint_z = float(body.bind_transforms[head_index, 2, 3])
    cavities = body.rest_vertices[list(EYE_CAVITY_VERTICES["left"]) + list(EYE_CAVITY_VERTICES["right"])]
    top_z = float(head[:, 2].max())
    skull = head[head[:, 2] > joint_z]
    centre = np.array([0.0, 0.5 * (skull[:, 1].min() + skull[:, 1].max()), 0.5 * (joint_z + top_z)])
    return _Head(centre, joint_z, top_z, float(cavities[:, 1].mean()), float(skull[:, 1].max()), head_index), dominant


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


#: Per style: hairline height at the forehead and at the back (0 = Head joint, 1 = crown),
#: thickness on top (m), whether the ears stay bare, and whether the hair hangs (bob).
_STYLES = {
    "crop": (0.80, 0.30, 0.010, True, False),
    "short": (0.74, 0.22, 0.022, True, False),
    "bob": (0.70, -0.55, 0.020, False, True),
    "ponytail": (0.72, 0.15, 0.012, True, False),
}


def hair(body, normals, style, surface):
    """Return the hair of ``style`` (one of ``HAIR_STYLES``) and the body faces it covers.

    Returns
    -------
    Garment
        Rigid on the ``Head`` joint.
    (F,) bool
        Body faces under the cap (painted in the hair colour, so no skin shows through).
    """
    head, dominant = _head(body)
    front_h, back_h, thickness, bare_ears, hangs = _STYLES[style]
    vertices = body.rest_vertices.astype(np.float64)
    x, y, z = vertices.T
    h = (z - head.joint_z) / (head.top_z - head.joint_z)
    depth = np.clip((y - head.front_y) / (head.back_y - head.front_y), 0.0, 1.0)
    hairline = front_h + (back_h - front_h) * _smoothstep((depth - 0.1) / 0.8)
    neck = body.joint_index("Neck")
    candidates = (dominant == head.head_index) | (hangs & (dominant == neck))
    inside = candidates & (h > hairline)
    if bare_ears:
        ear = (np.abs(x - head.centre[0]) > 0.058) & (h < 0.55) & (depth < 0.75)
        inside &= ~ear
    covered = inside[body.faces].all(axis=1)
    used, faces = _sub_mesh(body.faces, covered)
    rest = vertices[used]
    radial = rest - head.centre
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    direction = normals[used] + radial
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    # Thin at the hairline, full a quarter of the head's height above it.
    ramp = np.clip((h[used] - hairline[used]) / 0.25, 0.25, 1.0)
    points = rest + (thickness * ramp)[:, None] * direction
    if hangs:
        points = _hang(points, rest, head, h[used], thickness)
    points = _taubin(points, faces, 6 if hangs else 3, rest, direction, 0.002)
    if style == "ponytail":
        tail_points, tail_faces = _ponytail(points, head)
        faces = np.concatenate([faces, tail_faces + len(points)])
        points = np.concatenate([points, tail_points])
    indices, weights = _rigid(len(points), head.head_index)
    parts = ((surface, np.arange(len(faces), dtype=np.int32)),)
    garment = Garment("Hair", points.astype(np.float32), faces.astype(np.int32), indices, weights, parts)
    return garment, covered


def _hang(points, rest, head, h, thickness):
    """Return hair points below the head's widest line pushed out to hang straight down from it."""
    equator = 0.45
    ring = points[np.abs(h - equator) < 0.08]
    if len(ring) < 8:
        return points
    offset = points[:, :2] - head.centre[:2]
    angle = np.arctan2(offset[:, 1], offset[:, 0])
    radius = np.linalg.norm(offset, axis=1)
    ring_offset = ring[:, :2] - head.centre[:2]
    ring_angle = np.arctan2(ring_offset[:, 1], ring_offset[:, 0])
    ring_radius = np.linalg.norm(ring_offset, axis=1)
    order = np.argsort(ring_angle)
    angles = np.concatenate([ring_angle[order] - 2 * np.pi, ring_angle[order], ring_angle[order] + 2 * np.pi])
    radii = np.tile(ring_radius[order], 3)
    # The widest line, as a function of the direction around the head; the hem flares a little.
    wanted = np.interp(angle, angles, radii) + thickness * 0.6 * np.clip(equator - h, 0.0, 1.0)
    below = h < equator
    scale = np.where(below, np.maximum(wanted / np.maximum(radius, 1e-6), 1.0), 1.0)
    out = points.copy()
    out[:, :2] = head.centre[:2] + offset * scale[:, None]
    return out


def _tube(path, radii, segments):
    """Return points and faces of a tube along ``path`` (r, 3) with ``radii`` (r,), capped at the end."""
    tangents = np.gradient(path, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    side = np.cross(tangents, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    other = np.cross(tangents, side)
    angle = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    ring = np.cos(angle)[None, :, None] * side[:, None] + np.sin(angle)[None, :, None] * other[:, None]
    points = (path[:, None] + radii[:, None, None] * ring).reshape(-1, 3)
    faces = []
    for r in range(len(path) - 1):
        for s in range(segments):
            a, b = r * segments + s, r * segments + (s + 1) % segments
            c, d = a + segments, b + segments
            faces += [[a, c, d], [a, d, b]]
    tip = len(points)
    last = (len(path) - 1) * segments
    faces += [[last + s, tip, last + (s + 1) % segments] for s in range(segments)]
    points = np.concatenate([points, path[-1:] + tangents[-1:] * radii[-1]])
    faces = np.array(faces, dtype=np.int32)
    # Orient outwards: flip when the first face's normal points at the axis.
    a, b, c = points[faces[0]]
    if np.dot(np.cross(b - a, c - a), a - path[0]) < 0:
        faces = faces[:, ::-1]
    return points, faces


def _ponytail(cap_points, head):
    """Return a ponytail tube hanging from the back of the crown, (p, 3) points and faces."""
    height = head.joint_z + 0.55 * (head.top_z - head.joint_z)
    band = cap_points[np.abs(cap_points[:, 2] - height) < 0.01]
    back = band[np.argmax(band[:, 1])] if len(band) else head.centre + [0.0, 0.09, 0.0]
    s = np.linspace(0.0, 1.0, 9)
    path = back + np.stack([np.zeros_like(s), 0.04 * np.sin(s * np.pi * 0.6) - 0.01, -0.24 * s], axis=1)
    radii = 0.024 * (1.0 - 0.65 * s) * np.clip(0.6 + 2.0 * s, 0.0, 1.0)
    return _tube(path, radii, 8)


def _orient(points, faces, outward):
    """Return ``faces`` wound so their normals point along ``outward`` (3,) on average."""
    a, b, c = (points[faces[:, i]] for i in range(3))
    return faces if np.cross(b - a, c - a).sum(axis=0) @ outward >= 0 else faces[:, ::-1]


def _front_surface_y(vertices, normals, candidates, x, z):
    """Return the y of the front-facing skin nearest each (x, z), and its normal."""
    points = vertices[candidates][:, [0, 2]]
    nearest = candidates[np.argmin(((points[None] - np.stack([x, z], axis=1)[:, None]) ** 2).sum(axis=2), axis=1)]
    return vertices[nearest, 1], normals[nearest]


def eyes(body, normals, sclera, iris, pupil):
    """Return both eyes as one garment (``Eyes``), rigid on ``Head``.

    anny's lids are closed skin over each eye cavity, so each eye is a cap of a 16 mm sphere laid
    over the lid: an almond 28 x 11 mm around the cavity's centre, its middle 1 mm in front of
    the lid, its corners sinking into the skin. Iris and pupil are the rings within
    ``IRIS_RADIUS_M`` / ``PUPIL_RADIUS_M`` of the middle (the lids clip the iris top and bottom).
    """
    head, dominant = _head(body)
    vertices = body.rest_vertices.astype(np.float64)
    front = np.flatnonzero((dominant == head.head_index) & (normals[:, 1] < -0.5))
    radii = np.array([0.0, 0.0012, PUPIL_RADIUS_M, 0.004, IRIS_RADIUS_M, 0.0075, 0.0095, 0.0115, 0.013, 0.014])
    angles = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    half_width, half_height, sphere = 0.014, 0.0055, 0.016
    almond = 1.0 / np.sqrt(np.cos(angles) ** 2 / half_width ** 2 + np.sin(angles) ** 2 / half_height ** 2)
    grid = np.minimum(radii[1:, None], almond[None])
    u = (grid * np.cos(angles)).ravel()
    v = (grid * np.sin(angles)).ravel()
    segments = len(angles)
    faces, ring = [], []
    for s in range(segments):
        faces.append([0, 1 + s, 1 + (s + 1) % segments])
        ring.append(0)
    for r in range(len(radii) - 2):
        for s in range(segments):
            a, b = 1 + r * segments + s, 1 + r * segments + (s + 1) % segments
            faces += [[a, a + segments, b + segments], [a, b + segments, b]]
            ring += [r + 1, r + 1]
    faces, ring = np.array(faces), np.array(ring)
    outer = radii[1:][ring]  # each face's outer ring radius
    looks = ((pupil, outer <= PUPIL_RADIUS_M), (iris, (outer > PUPIL_RADIUS_M) & (outer <= IRIS_RADIUS_M)),
             (sclera, outer > IRIS_RADIUS_M))
    points, all_faces, parts = [], [], {surface: [] for surface, _ in looks}
    for side in ("left", "right"):
        cavity = vertices[list(EYE_CAVITY_VERTICES[side])]
        centre_x, centre_z = cavity[:, 0].mean(), cavity[:, 2].mean()
        lid_y, _ = _front_surface_y(vertices, normals, front, np.array([centre_x]), np.array([centre_z]))
        x, z = centre_x + np.concatenate([[0.0], u]), centre_z + np.concatenate([[0.0], v])
        r2 = (x - centre_x) ** 2 + (z - centre_z) ** 2
        y = lid_y[0] - 0.001 + sphere - np.sqrt(sphere ** 2 - r2)
        eye_points = np.stack([x, y, z], axis=1)
        base = sum(len(p) for p in points)
        for surface, mask in looks:
            parts[surface].append(sum(len(f) for f in all_faces) + np.flatnonzero(mask))
        all_faces.append(_orient(eye_points, faces, np.array([0.0, -1.0, 0.0])) + base)
        points.append(eye_points)
    points = np.concatenate(points)
    indices, weights = _rigid(len(points), head.head_index)
    return Garment("Eyes", points.astype(np.float32), np.concatenate(all_faces).astype(np.int32), indices, weights,
                   tuple((surface, np.concatenate(ids).astype(np.int32)) for surface, ids in parts.items()))


def brows(body, normals, surface):
    """Return both eyebrows as one garment (``Brows``): arched strips on the skin above the eyes."""
    head, dominant = _head(body)
    vertices = body.rest_vertices.astype(np.float64)
    front = (dominant == head.head_index) & (normals[:, 1] < -0.4)
    candidates = np.flatnonzero(front)
    u = np.linspace(-1.0, 1.0, 9)
    points, faces = [], []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        cavity = vertices[list(EYE_CAVITY_VERTICES[side])]
        centre_x = cavity[:, 0].mean()
        half = 0.5 * np.ptp(cavity[:, 0])
        centre_z = cavity[:, 2].mean()
        # Inner end near the nose (u = -1) is the thickest; the arch peaks two thirds out.
        x = centre_x + sign * (0.1 * half + 1.05 * half * u)
        middle = centre_z + 0.013 + 0.004 * (1.0 - (u - 0.3) ** 2 / 1.7 ** 2)
        width = 0.0062 * (1.0 - 0.5 * (u + 1.0) / 2.0)
        strip = []
        for z in (middle - width / 2, middle + width / 2):
            skin_y, skin_normal = _front_surface_y(vertices, normals, candidates, x, z)
            strip.append(np.stack([x, skin_y, z], axis=1) + 0.0015 * skin_normal)
        strip = np.concatenate(strip)
        base = sum(len(p) for p in points)
        lower, upper = base + np.arange(len(u)), base + len(u) + np.arange(len(u))
        quads = [[lower[i], lower[i + 1], upper[i + 1], upper[i]] for i in range(len(u) - 1)]
        tris = np.array([[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads])
        faces.append(_orient(np.concatenate(points + [strip]), tris, np.array([0.0, -1.0, 0.0])))
        points.append(strip)
    points = np.concatenate(points)
    indices, weights = _rigid(len(points), head.head_index)
    faces = np.concatenate(faces).astype(np.int32)
    return Garment("Brows", points.astype(np.float32), faces, indices, weights,
                   ((surface, np.arange(len(faces), dtype=np.int32)),))


def dress(body, surfaces, hair_style):
    """Return the character's look: (garments, body face regions repainted under the hair).

    Parameters
    ----------
    body : BodyModel
    surfaces : dict[str, Surface]
        Keys ``hair``, ``brows``, ``sclera``, ``iris``, ``pupil``, ``shirt``, ``trousers``, ``shoes``.
    hair_style : str
        One of ``HAIR_STYLES``.

    Returns
    -------
    tuple of Garment
        Hair, Brows, Eyes, Top, Bottom, Shoes.
    (F,) int8
        The body's face regions with the hair region made the faces under the hair cap.
    """
    normals = vertex_normals(body.rest_vertices.astype(np.float64), body.faces)
    regions = np.array(body.face_regions)
    hair_garment, covered = hair(body, normals, hair_style, surfaces["hair"])
    regions[regions == HAIR] = SKIN
    regions[covered] = HAIR
    garments = (
        hair_garment,
        brows(body, normals, surfaces["brows"]),
        eyes(body, normals, surfaces["sclera"], surfaces["iris"], surfaces["pupil"]),
        shell(body, normals, regions == SHIRT, 0.007, 0.004, 8, surfaces["shirt"], "Top"),
        shell(body, normals, regions == TROUSERS, 0.008, 0.004, 8, surfaces["trousers"], "Bottom"),
        shell(body, normals, regions == SHOES, 0.006, 0.004, 4, surfaces["shoes"], "Shoes",
              floor_m=float(body.rest_vertices[:, 2].min())),
    )
    return garments, regions
