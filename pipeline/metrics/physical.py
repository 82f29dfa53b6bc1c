"""FS, FP, HSP and HHP as upstream Sitcom-Crafter's ``eval-long-story.py`` defines them
(reference §7), on our 67 SSM2 markers, our scene SDF and our collision proxies.

One departure, forced by the body model: upstream's per-marker height threshold is "the
marker's rest height minus the lowest joint's", and SMPL-X's joint set includes heel and
toe landmarks on the sole, so its lowest joint lies on the floor. Our mixamo skeleton's
lowest joint (the toe base) is 3 cm above the sole, which would push every threshold 3 cm
below the floor and make FS and FP vacuous; we use the rest sole (z = 0) instead.

HHP's inside tests on the closed collision proxies count vertical-ray crossings
(:func:`inside_mask`), which decide as the thresholded winding numbers do and are many
times faster; per-frame scores (:func:`frame_penetration`) serve HHP and the collision
module alike.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.markers import FOOT_MARKER_INDICES

#: Contact test of FS: squared per-frame displacement below this (m²/frame²) ...
CONTACT_SPEED2 = 0.001
#: ... and height below the threshold plus this, metres.
CONTACT_HEIGHT_M = 0.005
#: A foot supports the body while its lowest marker is within this of its rest height, metres ...
FOOT_TOUCH_M = 0.005
#: ... and its supporting markers are those within this of the lowest one, metres.
SUPPORT_BAND_M = 0.01
#: The issue's literal contact ("height <= 2 cm above the rest sole"), reported beside the gate, metres.
LITERAL_CONTACT_M = 0.02
#: ``FOOT_MARKER_INDICES`` lists one foot's markers, then the other's.
FOOT_MARKERS_PER_FOOT = 3
#: HHP samples every this many frames, as upstream.
HHP_STRIDE = 10
WINDING_INSIDE = 0.99


def foot_thresholds(body) -> np.ndarray:
    """Return the per-foot-marker height thresholds, (6,) metres: rest height above the rest sole."""
    rest = body.marker_rest_positions[list(FOOT_MARKER_INDICES), 2].astype(np.float64)
    return rest - float(body.rest_vertices[:, 2].min())


def foot_sliding_frames(markers, thresholds) -> np.ndarray:
    """Return each frame step's foot sliding, (T-1,) m²/frame²: the mean squared displacement of
    the feet markers in contact over that step (0 where none is in contact).

    Parameters
    ----------
    markers : (T, 67, 3) float
        Metres, world space, floor at z = 0.
    thresholds : (6,) float
        From :func:`foot_thresholds`.
    """
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    if len(feet) < 2:
        return np.zeros(0)
    velocity = np.diff(feet, axis=0)
    height = feet[:-1, :, 2]
    contact = (np.sum(velocity ** 2, axis=-1) < CONTACT_SPEED2) & (height < thresholds + CONTACT_HEIGHT_M)
    per_marker = np.mean(velocity ** 2, axis=-1)
    counts = contact.sum(axis=1)
    return np.where(counts > 0, np.sum(per_marker * contact, axis=1) / np.maximum(counts, 1), 0.0)


def foot_sliding(markers, thresholds) -> float:
    """Return FS: the mean over frame steps of :func:`foot_sliding_frames`."""
    per_frame = foot_sliding_frames(markers, thresholds)
    return float(per_frame.mean()) if len(per_frame) else 0.0


def foot_support(markers, thresholds) -> np.ndarray:
    """Return which feet markers support the body, per frame, (T, 6) bool.

    A foot supports while its lowest marker is within ``FOOT_TOUCH_M`` of its rest height;
    its supporting markers are then those within ``SUPPORT_BAND_M`` of that lowest marker:
    the whole sole when flat, the heel alone as it strikes, ball and toes as the heel rises.
    A marker lifted by the foot's roll moves because the foot turns about its support, not
    because the support slides, and is not counted (the issue's literal "within 2 cm of the
    rest sole" counts the heel rising over a planted ball, and the heel's last centimetres
    before it strikes at 0.3-3 m/s). ``markers`` (T, 67, 3) and ``thresholds`` (6,) are as for
    :func:`foot_sliding`.
    """
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    above = (feet[:, :, 2] - thresholds).reshape(len(feet), -1, FOOT_MARKERS_PER_FOOT)
    lowest = above.min(axis=2, keepdims=True)
    return ((lowest <= FOOT_TOUCH_M) & (above <= lowest + SUPPORT_BAND_M)).reshape(len(feet), -1)


def skate_contact(markers, thresholds, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the feet markers' horizontal speeds and whether each is in contact, per frame step.

    A marker is in contact over a frame step when it supports the body at both ends
    (:func:`foot_support`). ``markers`` (T, 67, 3) and ``thresholds`` (6,) are as for
    :func:`foot_sliding`; ``fps`` is frames per second.

    Returns
    -------
    speed : (T-1, 6) float64
        cm/s.
    contact : (T-1, 6) bool
    """
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    if len(feet) < 2:
        return np.zeros((0, feet.shape[1])), np.zeros((0, feet.shape[1]), dtype=bool)
    support = foot_support(markers, thresholds)
    speed = np.linalg.norm(np.diff(feet[:, :, :2], axis=0), axis=-1) * fps * 100.0
    return speed, support[:-1] & support[1:]


def skate_speeds(markers, thresholds, fps: float) -> np.ndarray:
    """Return the horizontal speeds of feet markers in contact (:func:`skate_contact`), (n,) float64 cm/s.

    FS squares per-frame steps, so a steady 1 cm per frame of sliding (30 cm/s) scores 1e-4
    and passes its gate; speed in physical units does not hide it.
    """
    speed, contact = skate_contact(markers, thresholds, fps)
    return speed[contact]


def literal_skate_speeds(markers, thresholds, fps: float) -> np.ndarray:
    """Return the horizontal speeds (n,) cm/s of feet markers within ``LITERAL_CONTACT_M`` of their
    rest height at both ends of a frame step: the issue's words, reported beside the gate's
    :func:`skate_speeds` (it also counts heels in their last 2 cm before they strike and heels
    rising over a planted ball, which real capture does at 10-300 cm/s)."""
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    if len(feet) < 2:
        return np.zeros(0)
    low = feet[:, :, 2] - thresholds <= LITERAL_CONTACT_M
    speed = np.linalg.norm(np.diff(feet[:, :, :2], axis=0), axis=-1) * fps * 100.0
    return speed[low[:-1] & low[1:]]


def skate_summary(speeds, name: str = "skate") -> dict:
    """Return ``{"<name>_mean_cm_s", "<name>_p99_cm_s"}`` of contact speeds (None when there are none)."""
    speeds = np.asarray(speeds, dtype=np.float64)
    if not len(speeds):
        return {f"{name}_mean_cm_s": None, f"{name}_p99_cm_s": None}
    return {f"{name}_mean_cm_s": float(speeds.mean()), f"{name}_p99_cm_s": float(np.percentile(speeds, 99))}


def foot_penetration_frames(markers, thresholds) -> np.ndarray:
    """Return each frame's mean depth |h - thr| of the feet markers below their threshold, (T,) metres."""
    height = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES), 2]
    below = height < thresholds
    counts = below.sum(axis=1)
    depth = np.abs(height - thresholds) * below
    return np.where(counts > 0, depth.sum(axis=1) / np.maximum(counts, 1), 0.0)


def foot_penetration(markers, thresholds) -> float:
    """Return FP: the mean over frames of :func:`foot_penetration_frames`, metres."""
    per_frame = foot_penetration_frames(markers, thresholds)
    return float(per_frame.mean()) if len(per_frame) else 0.0


def scene_penetration_frames(markers, sdf) -> np.ndarray:
    """Return each frame's number of markers inside the scene, (T,) int.

    Inside is upstream's SDF < 0, plus the fine voxels of parts thinner than the SDF's
    cell (:meth:`pipeline.scene.sdf.SdfGrid.inside`): a 4 cm door leaf holds no 5 cm cell
    centre, and interpolated distances stay positive across it.

    Parameters
    ----------
    markers : (T, 67, 3) float
    sdf : SdfGrid, or anything with ``inside(points (n, 3)) -> (n,) bool``
    """
    markers = np.asarray(markers, dtype=np.float64)
    return sdf.inside(markers.reshape(-1, 3)).reshape(markers.shape[:2]).sum(axis=1)


def scene_penetration(markers, sdf) -> float:
    """Return HSP: the mean over frames of :func:`scene_penetration_frames`."""
    per_frame = scene_penetration_frames(markers, sdf)
    return float(per_frame.mean()) if len(per_frame) else 0.0


def winding_numbers(points, vertices, faces) -> np.ndarray:
    """Return the generalized winding number of each point w.r.t. a triangle mesh, (n,).

    Van Oosterom-Strackee solid angles summed over triangles, divided by 4π: ~1 inside a
    closed, outward-oriented mesh, ~0 outside, graceful for holes.

    Parameters
    ----------
    points : (n, 3) float
    vertices : (V, 3) float
    faces : (F, 3) int
    """
    triangles = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
    a, b, c = (triangles[None, :, k] - np.asarray(points, dtype=np.float64)[:, None] for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
    numerator = np.einsum("nfi,nfi->nf", a, np.cross(b, c))
    denominator = (la * lb * lc + np.einsum("nfi,nfi->nf", a, b) * lc
                   + np.einsum("nfi,nfi->nf", b, c) * la + np.einsum("nfi,nfi->nf", c, a) * lb)
    return 2 * np.arctan2(numerator, denominator).sum(axis=1) / (4 * np.pi)


#: Tolerances of :func:`inside_mask`'s ray test, far above float64 rounding at body scale:
#: twice a projected triangle's area on the point's side of an edge (m²), and six times the
#: signed volume of the point and a triangle (m³). Points within them go to the solid angles.
RAY_EDGE_TOLERANCE_M2 = 1e-12
RAY_PLANE_TOLERANCE_M3 = 1e-12
#: Cell of the grid that pairs points with triangles, and how far a triangle's box is grown, metres.
RAY_CELL_M = 0.03
RAY_CELL_MARGIN_M = 1e-6


def is_closed(faces) -> bool:
    """Return whether a triangle mesh is closed and consistently oriented: every directed edge
    appears once and its reverse once.

    Parameters
    ----------
    faces : (F, 3) int
    """
    faces = np.asarray(faces, dtype=np.int64)
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    forward = np.unique(edges, axis=0)
    backward = np.unique(edges[:, ::-1], axis=0)
    return len(forward) == len(edges) and np.array_equal(forward, backward)


def inside_mask(points, vertices, faces, mesh_of=None) -> np.ndarray:
    """Return whether each point is inside a closed mesh, ``|winding number| >= WINDING_INSIDE``, (n,) bool.

    The decision of thresholding :func:`winding_numbers`, many times faster: on a closed,
    consistently oriented mesh (:func:`is_closed`) the winding number of a point is the
    signed count of the surface crossings of any ray from it, here the vertical one. Each
    point meets only the triangles whose projected bounding box shares its cell of a
    ``RAY_CELL_M`` grid; per pair, three edge functions and a signed volume, all linear in
    the point. Points whose ray passes within rounding of a triangle's edge, or that lie
    within rounding of a triangle's plane, get :func:`winding_numbers` itself.

    Parameters
    ----------
    points : (n, 3) float
        Metres.
    vertices : (V, 3) or (T, V, 3) float
        One mesh, or T poses of it (metres, the frame of ``points``).
    faces : (F, 3) int
        A closed, consistently oriented mesh; other meshes need :func:`winding_numbers`.
    mesh_of : (n,) int, optional
        With T poses: the pose each point is tested against.
    """
    points = np.asarray(points, dtype=np.float64)
    meshes = np.asarray(vertices, dtype=np.float64)
    if meshes.ndim == 2:
        meshes, mesh_of = meshes[None], np.zeros(len(points), np.int64)
    inside = np.zeros(len(points), bool)
    if not len(points):
        return inside
    used, mesh_of = np.unique(np.asarray(mesh_of, dtype=np.int64), return_inverse=True)
    meshes = meshes[used]
    center = meshes.mean(axis=1, keepdims=True)  # small coordinates, small rounding
    local = points - center[mesh_of, 0]
    corners = (meshes - center)[:, np.asarray(faces)].reshape(-1, 3, 3)  # (T F, corner, xyz)
    box_low = np.minimum(np.minimum(corners[:, 0], corners[:, 1]), corners[:, 2])  # (T F, xyz)
    box_high = np.maximum(np.maximum(corners[:, 0], corners[:, 1]), corners[:, 2])
    # only triangles that can meet a point's ray: over some point's xy and not wholly below them all
    point_low, point_high = np.full((len(meshes), 3), np.inf), np.full((len(meshes), 3), -np.inf)
    np.minimum.at(point_low, mesh_of, local)
    np.maximum.at(point_high, mesh_of, local)
    mesh = np.repeat(np.arange(len(meshes)), len(faces))
    kept = np.flatnonzero(np.all(box_low[:, :2] <= point_high[mesh, :2] + RAY_CELL_MARGIN_M, axis=1)
                          & np.all(box_high[:, :2] >= point_low[mesh, :2] - RAY_CELL_MARGIN_M, axis=1)
                          & (box_high[:, 2] >= point_low[mesh, 2] - RAY_CELL_MARGIN_M))
    corners, box_low, box_high, mesh = corners[kept], box_low[kept], box_high[kept], mesh[kept]

    x, y, z = corners[..., 0].T, corners[..., 1].T, corners[..., 2].T  # (3, kept) each
    xj, yj, xk, yk = x[[1, 2, 0]], y[[1, 2, 0]], x[[2, 0, 1]], y[[2, 0, 1]]
    # E_i(p) = ex_i p_x + ey_i p_y + e1_i: twice the signed area of (v_j, v_k, p) projected on xy.
    # sum_i E_i is twice the triangle's area A, and p's projection is inside the triangle iff
    # every E_i has A's sign. D(p) = sum_i E_i(p) (z_i - p_z) = A times the height of the
    # triangle's plane above p. Every triangle is flipped to A > 0, its crossing counted by A's sign.
    area = (xj * yk - xk * yj).sum(axis=0)
    orientation = np.where(area < 0, -1.0, 1.0)
    ex, ey, e1 = (yj - yk) * orientation, (xk - xj) * orientation, (xj * yk - xk * yj) * orientation
    dx, dy, d1, dz = (ex * z).sum(axis=0), (ey * z).sum(axis=0), (e1 * z).sum(axis=0), -area * orientation

    # triangles into the cells their projected bounding boxes (plus rounding) touch
    low = np.floor((box_low[:, :2] - RAY_CELL_MARGIN_M) / RAY_CELL_M).astype(np.int64)
    high = np.floor((box_high[:, :2] + RAY_CELL_MARGIN_M) / RAY_CELL_M).astype(np.int64)
    origin = low.min(axis=0, initial=0)
    low, high = low - origin, high - origin
    side = int(high.max(initial=0)) + 1
    span = high - low + 1  # (kept, 2)
    per_triangle = span[:, 0] * span[:, 1]
    triangle = np.repeat(np.arange(len(per_triangle)), per_triangle)
    step = np.arange(len(triangle)) - np.repeat(np.cumsum(per_triangle) - per_triangle, per_triangle)
    span_y = span[triangle, 1]
    key = (mesh[triangle] * side + low[triangle, 0] + step // span_y) * side + low[triangle, 1] + step % span_y
    order = np.argsort(key)
    key, triangle = key[order], triangle[order]

    point_cell = np.floor(local[:, :2] / RAY_CELL_M).astype(np.int64) - origin
    on_grid = np.all((point_cell >= 0) & (point_cell < side), axis=1)
    point_key = (mesh_of * side + point_cell[:, 0]) * side + point_cell[:, 1]
    first = np.searchsorted(key, point_key, "left")
    count = np.where(on_grid, np.searchsorted(key, point_key, "right") - first, 0)
    pair_point = np.repeat(np.arange(len(points)), count)
    pair_triangle = triangle[np.arange(len(pair_point)) + np.repeat(first - np.cumsum(count) + count, count)]

    px, py = local[pair_point, 0], local[pair_point, 1]
    edges = ex[:, pair_triangle] * px + ey[:, pair_triangle] * py + e1[:, pair_triangle]  # (3, pairs)
    lowest = np.minimum(np.minimum(edges[0], edges[1]), edges[2])
    near = np.flatnonzero(lowest > -RAY_EDGE_TOLERANCE_M2)
    pair_point, pair_triangle, surely = pair_point[near], pair_triangle[near], lowest[near] > RAY_EDGE_TOLERANCE_M2
    height = (dx[pair_triangle] * local[pair_point, 0] + dy[pair_triangle] * local[pair_point, 1]
              + dz[pair_triangle] * local[pair_point, 2] + d1[pair_triangle])
    crossing = surely & (height > RAY_PLANE_TOLERANCE_M3)
    signed = np.bincount(pair_point[crossing], weights=orientation[pair_triangle[crossing]], minlength=len(points))
    inside[:] = np.rint(signed) != 0
    unsure = np.zeros(len(points), bool)
    unsure[pair_point[~surely | (np.abs(height) <= RAY_PLANE_TOLERANCE_M3)]] = True
    for index in np.unique(mesh_of[unsure]):
        which = np.flatnonzero(unsure & (mesh_of == index))
        inside[which] = np.abs(winding_numbers(points[which], meshes[index], faces)) >= WINDING_INSIDE
    return inside


#: Frames whose inside tests run as one batch, and inside points per batch of nearest-vertex
#: distances: bound the working memory to some tens of MB.
FRAME_BLOCK = 64
DISTANCE_BLOCK = 2048


def _inside_costs(points, others, faces, closed: bool = True) -> np.ndarray:
    """Return HHP's one-way cost per frame, (n,) m²: over the points of each frame inside the
    other body, the squared distance to its nearest vertex.

    Only points in ``others``' bounding box of their frame are tested, since a point outside
    it has winding number 0; on a closed mesh the tests are :func:`inside_mask`'s ray counts.
    Each frame's sum runs over its inside points in vertex order, as the reference does, and
    ``min`` commutes with ``sqrt``: the frame-by-frame winding-number loop's values to the last bit
    (the reference in ``tests/metrics/hhp_reference.py``).

    Parameters
    ----------
    points, others : (n, 3, P) float64
        Metres, per frame, coordinate-major (contiguous planes are many times faster to reduce).
    faces : (F, 3) int
        ``others``' triangles.
    closed : bool
        Whether ``faces`` is closed (:func:`is_closed`); if not, winding numbers decide.
    """
    costs = np.zeros(len(points))
    low, high = others.min(axis=2), others.max(axis=2)
    near = np.ones(points.shape[::2], bool)
    for axis in range(3):
        near &= (points[:, axis] >= low[:, axis, None]) & (points[:, axis] <= high[:, axis, None])
    frame, vertex = np.nonzero(near)  # frame-major, as each frame's points in vertex order
    if not len(frame):
        return costs
    tested = points[frame, :, vertex]
    meshes = others.transpose(0, 2, 1)
    inside = np.zeros(len(frame), bool)
    bounds = np.searchsorted(frame, np.unique(frame)[::FRAME_BLOCK].tolist() + [len(points)])
    for begin, end in zip(bounds[:-1], bounds[1:]):
        if closed:
            inside[begin:end] = inside_mask(tested[begin:end], meshes, faces, frame[begin:end])
        else:
            for f in np.unique(frame[begin:end]):
                these = begin + np.flatnonzero(frame[begin:end] == f)
                inside[these] = np.abs(winding_numbers(tested[these], meshes[f], faces)) >= WINDING_INSIDE
    frame, tested = frame[inside], tested[inside]
    if not len(frame):
        return costs
    squared = np.empty(len(frame))
    for begin in range(0, len(frame), DISTANCE_BLOCK):
        f, p = frame[begin:begin + DISTANCE_BLOCK], tested[begin:begin + DISTANCE_BLOCK]
        gap = p[:, 0, None] - others[f, 0]
        distance2 = gap * gap  # summed x, y, z in turn, as np.linalg.norm does
        for axis in (1, 2):
            gap = p[:, axis, None] - others[f, axis]
            distance2 += gap * gap
        squared[begin:begin + len(f)] = np.sqrt(distance2.min(axis=1)) ** 2
    edges = np.flatnonzero(np.diff(frame)) + 1
    for f, part in zip(frame[np.concatenate([[0], edges])], np.split(squared, edges)):
        costs[f] = np.sum(part)
    return costs


def frame_penetration(proxy_a, faces_a, proxy_b, faces_b, closed: tuple[bool, bool] | None = None) -> np.ndarray:
    """Return each frame's penetration score of two skinned proxies (m², HHP of that frame alone), (n,).

    Each proxy vertex of one body inside the other adds its squared distance to the other's
    nearest vertex, both ways. Only frames where the two bodies' bounding boxes overlap can
    score; on closed meshes the inside tests are :func:`inside_mask`'s.

    Parameters
    ----------
    proxy_a, proxy_b : (n, P, 3) float
        Metres, per frame.
    faces_a, faces_b : (F, 3) int
    closed : (bool, bool), optional
        Whether each proxy mesh is closed (:func:`is_closed`); found from the faces if not given.
    """
    if closed is None:
        closed = is_closed(faces_a), is_closed(faces_b)
    planes_a, planes_b = (np.ascontiguousarray(np.asarray(p).transpose(0, 2, 1), dtype=np.float64)
                          for p in (proxy_a, proxy_b))
    scores = np.zeros(len(planes_a))
    overlap = np.flatnonzero(np.all(planes_a.min(axis=2) <= planes_b.max(axis=2), axis=1)
                             & np.all(planes_b.min(axis=2) <= planes_a.max(axis=2), axis=1))
    if len(overlap):
        planes_a, planes_b = planes_a[overlap], planes_b[overlap]
        scores[overlap] = (_inside_costs(planes_a, planes_b, faces_b, closed[1])
                           + _inside_costs(planes_b, planes_a, faces_a, closed[0]))
    return scores


def human_penetration(proxy_a, faces_a, proxy_b, faces_b, stride: int = HHP_STRIDE) -> float:
    """Return HHP of two characters: summed squared depth (m²) over sampled frames with mutual penetration.

    Every ``stride``-th frame, each proxy vertex of one body inside the other (winding
    number ≥ 0.99) adds its squared distance to the other's nearest proxy vertex, both
    ways; the total is divided by the number of sampled frames whose score is positive.

    Parameters
    ----------
    proxy_a, proxy_b : (T, P, 3) float
        Skinned collision proxies, metres (trimmed to the same length).
    faces_a, faces_b : (F, 3) int
    """
    sampled = np.arange(0, min(len(proxy_a), len(proxy_b)), stride)
    scores = frame_penetration(np.asarray(proxy_a)[sampled], faces_a, np.asarray(proxy_b)[sampled], faces_b)
    total, penetrating = 0.0, 0
    for score in scores[scores > 0]:  # in frame order, as a frame-by-frame loop adds them
        total += float(score)
        penetrating += 1
    return total / penetrating if penetrating else 0.0
