"""Scene-aware placement and refinement of a two-person interaction, in torch (paper §3.2, §B.2).

The clean choreography (canonical pair frame) is placed in the scene by a pair position
``c`` (2,) and heading ``phi`` (the canonical +X axis turned by ``phi``), and its trunk and
arm joints get smooth rotation offsets (a few temporal basis functions per joint). Both are
optimised with Adam against the paper's losses:

- scene penetration: the scene SDF sampled at the 67 markers and the collision-proxy
  vertices by trilinear grid sampling, hinge below a small clearance;
- human-human penetration: each body's proxy vertices inside the other's capsules;
- foot contact / skate: feet markers kept where the clean motion plants them;
- contact constraints: palm points onto their partner targets at the contact frames;
- a regulariser to the clean motion (markers and offsets), and a prior keeping the pair
  near where the characters stand.

A coarse search over headings and offsets (the same scene loss, no gradients) picks the
start, since scene penetration is far from convex in the placement.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import torch

from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply
from pipeline.motion.interaction import Choreography
from pipeline.motion.pose import SIDES, rig_for

#: Joints whose rotations the refinement may offset.
REFINED_JOINTS = ("Hips", "Spine", "Spine1", "Spine2", "Neck", "Head", "LeftShoulder", "LeftArm", "LeftForeArm",
                  "RightShoulder", "RightArm", "RightForeArm")
#: Temporal basis functions per refined joint.
BASIS = 6
#: Every this many frames enter the losses (contact frames always do).
FRAME_STEP = 6
ITERATIONS = 20
#: Loss weights.
WEIGHTS = {"scene": 300.0, "human": 300.0, "contact": 300.0, "feet": 100.0, "offsets": 0.05, "markers": 2.0,
           "prior": 0.3}
#: Partner shifts tried along the pair axis when no contact ties the distance, metres.
PARTNER_SHIFTS_M = (0.0, -0.2, -0.4)
MARKER_CLEARANCE_M = 0.02
PROXY_CLEARANCE_M = 0.01
#: Capsules (from joint, to joint, start fraction, end fraction) for the human-human loss.
CAPSULES = (("Hips", "Spine", 0.0, 1.0), ("Spine", "Spine1", 0.0, 1.0), ("Spine1", "Spine2", 0.0, 1.0),
            ("Spine2", "Neck", 0.0, 1.0), ("Neck", "Head", 1.0, 2.0),
            ("LeftArm", "LeftForeArm", 0.0, 1.0), ("LeftForeArm", "LeftHand", 0.0, 1.0),
            ("RightArm", "RightForeArm", 0.0, 1.0), ("RightForeArm", "RightHand", 0.0, 1.0),
            ("LeftUpLeg", "LeftLeg", 0.0, 1.0), ("LeftLeg", "LeftFoot", 0.0, 1.0),
            ("RightUpLeg", "RightLeg", 0.0, 1.0), ("RightLeg", "RightFoot", 0.0, 1.0))
_HAND_WORDS = ("Hand",)
_FOOT_WORDS = ("Foot", "ToeBase")

torch.set_num_threads(1)


@dataclass
class Placement:
    """Where the pair stands and how its motion was refined.

    Attributes
    ----------
    centre : (2,) float
        World xy of canonical origin (A's standing pelvis), metres.
    heading : float
        Rotation of the canonical frame about +Z, radians.
    offsets : list of (T, n, 3) float or None
        Per person, axis-angle offsets of ``REFINED_JOINTS`` per frame (right-multiplied onto the
        local rotations); None when the motion was not refined.
    losses : dict
        Final loss terms (unweighted).
    choreography : Choreography
        What was placed (B moved closer to A when the interaction has no contacts).
    """

    centre: np.ndarray
    heading: float
    offsets: list | None
    losses: dict
    choreography: Choreography


def shift_partner(choreo: Choreography, shift: float) -> Choreography:
    """Return the choreography with B moved ``shift`` metres along the A -> B axis (negative: closer)."""
    if shift == 0.0:
        return choreo
    axis = (choreo.xy[1] - choreo.xy[0]) / np.linalg.norm(choreo.xy[1] - choreo.xy[0])
    offset = shift * axis
    root = np.array(choreo.roots[1], dtype=np.float64)
    root[:, :2] += offset
    feet = np.array(choreo.feet[1], dtype=np.float64)
    feet[:, :2] += offset
    xy = choreo.xy.copy()
    xy[1] += offset
    return replace(choreo, roots=[choreo.roots[0], root], feet=[choreo.feet[0], feet], xy=xy)


def _skin_table(body, which):
    """Return the dense skin weights (n, J) and rest positions (n, 3) of the markers or the proxy."""
    if which == "markers":
        ids = body.marker_vertices
        rest, index, weight = body.rest_vertices[ids], body.skin_indices[ids], body.skin_weights[ids]
    else:
        rest, index, weight = body.proxy_vertices, body.proxy_skin_indices, body.proxy_skin_weights
    dense = np.zeros((len(rest), body.joint_count))
    np.add.at(dense, (np.arange(len(rest))[:, None], index), weight)
    return dense, np.asarray(rest, dtype=np.float64)


def _quat_matrix(q):
    w, x, y, z = q.unbind(-1)
    return torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1).reshape(q.shape[:-1] + (3, 3))


def _rodrigues(v):
    angle = torch.sqrt((v * v).sum(-1, keepdim=True) + 1e-12)
    k = v / angle
    kx, ky, kz = k.unbind(-1)
    zero = torch.zeros_like(kx)
    cross = torch.stack([zero, -kz, ky, kz, zero, -kx, -ky, kx, zero], -1).reshape(v.shape[:-1] + (3, 3))
    s, c = torch.sin(angle)[..., None], torch.cos(angle)[..., None]
    eye = torch.eye(3, dtype=v.dtype).expand(cross.shape)
    return eye + s * cross + (1 - c) * cross @ cross


def temporal_basis(frames: int, count: int = BASIS) -> np.ndarray:
    """Return smooth hat-like basis functions over frames, (frames, count) float64 (rows sum to 1)."""
    centres = np.linspace(0, frames - 1, count)
    width = (frames - 1) / max(count - 1, 1)
    t = np.arange(frames)[:, None]
    basis = np.clip(1 - np.abs(t - centres[None]) / width, 0, 1)
    basis = basis * basis * (3 - 2 * basis)
    return basis / basis.sum(axis=1, keepdims=True)


class _PairModel:
    """Torch forward model of both people: FK, markers, proxies, palms, capsules on chosen frames."""

    def __init__(self, bodies, choreo: Choreography, sdf, frames: np.ndarray):
        self.bodies, self.frames = bodies, frames
        self.sdf = torch.tensor(np.ascontiguousarray(np.transpose(sdf.values, (2, 1, 0))), dtype=torch.float32)[None, None]
        shape = np.array(sdf.values.shape, dtype=np.float64)
        self.sdf_low = _f32(sdf.origin)
        self.sdf_span = _f32((shape - 1) * sdf.cell)
        body = bodies[0]
        self.parents = body.parents
        self.refined = [body.joint_index(n) for n in REFINED_JOINTS]
        self.local = [_f32(_as_matrices(r[frames])) for r in choreo.rotations]
        self.root = [_f32(t[frames]) for t in choreo.roots]
        self.offsets = [_f32(b.rest_local_translations) for b in bodies]
        self.bind = [(_f32(b.bind_transforms[:, :3, :3]), _f32(b.bind_transforms[:, :3, 3]))
                     for b in bodies]
        self.tables = [{w: tuple(_f32(a) for a in _skin_table(b, w)) for w in ("markers", "proxy")}
                       for b in bodies]
        self.palm_joints = {s: (body.joint_index(f"{s}Hand"), body.joint_index(f"{s}HandMiddle1")) for s in ("Left", "Right")}
        self.capsules = [(body.joint_index(a), body.joint_index(b), s0, s1) for a, b, s0, s1 in CAPSULES]
        self.radii = [_f32(_capsule_radii(b)) for b in bodies]
        dominant = [b.proxy_skin_indices[np.arange(len(b.proxy_vertices)), np.argmax(b.proxy_skin_weights, 1)]
                    for b in bodies]
        names = [n.split(":")[-1] for n in body.joint_names]
        self.proxy_hand = [torch.tensor(np.array([any(w in names[j] for w in _HAND_WORDS) for j in d])) for d in dominant]
        self.proxy_foot = [torch.tensor(np.array([any(w in names[j] for w in _FOOT_WORDS) for j in d])) for d in dominant]
        self.marker_foot = torch.zeros(67, dtype=torch.bool)
        self.marker_foot[list(FOOT_MARKER_INDICES)] = True

    def pose(self, person, centre, heading, delta=None):
        """Return world joint rotations (F, J, 3, 3) and positions (F, J, 3) of one person."""
        local = self.local[person]
        if delta is not None:
            local = local.clone()
            local[:, self.refined] = local[:, self.refined] @ _rodrigues(delta)
        c, s = torch.cos(heading), torch.sin(heading)
        zero, one = torch.zeros_like(c), torch.ones_like(c)
        turn = torch.stack([c, -s, zero, s, c, zero, zero, zero, one]).reshape(3, 3)
        shift = torch.cat([centre, zero[None]])
        rotations, positions = [None] * local.shape[1], [None] * local.shape[1]
        rotations[0] = turn @ local[:, 0]
        positions[0] = self.root[person] @ turn.T + shift
        for j in range(1, local.shape[1]):
            p = self.parents[j]
            rotations[j] = rotations[p] @ local[:, j]
            positions[j] = positions[p] + (rotations[p] @ self.offsets[person][j][:, None])[..., 0]
        return torch.stack(rotations, 1), torch.stack(positions, 1)

    def points(self, person, rotations, positions, which):
        """Return linear-blend-skinned points (F, n, 3): blended ``world @ inv(bind)`` applied to the rest points."""
        dense, rest = self.tables[person][which]
        bind_r, bind_t = self.bind[person]
        linear = rotations @ bind_r.transpose(-1, -2)  # (F, J, 3, 3)
        shift = positions - (linear @ bind_t[..., None])[..., 0]
        frames, joints = linear.shape[:2]
        blended = dense @ torch.cat([linear.reshape(frames, joints, 9), shift], -1)  # (F, n, 12)
        return (blended[..., :9].reshape(frames, -1, 3, 3) @ rest[..., None])[..., 0] + blended[..., 9:]

    def palm(self, positions, side):
        a, b = self.palm_joints[side]
        return 0.5 * (positions[:, a] + positions[:, b])

    def sdf_at(self, points):
        normalised = 2 * (points - self.sdf_low) / self.sdf_span - 1
        grid = normalised.reshape(1, 1, 1, -1, 3)
        value = torch.nn.functional.grid_sample(self.sdf, grid, mode="bilinear", padding_mode="border",
                                                align_corners=True)
        return value.reshape(points.shape[:-1])

    def capsule_penetration(self, points, positions, person):
        """Return summed squared depth of ``points`` (F, n, 3) inside ``person``'s capsules."""
        a = torch.stack([positions[:, i] + s0 * (positions[:, j] - positions[:, i]) for i, j, s0, _ in self.capsules], 1)
        b = torch.stack([positions[:, i] + s1 * (positions[:, j] - positions[:, i]) for i, j, _, s1 in self.capsules], 1)
        ab = b - a
        rel = points[:, :, None] - a[:, None]
        u = ((rel * ab[:, None]).sum(-1) / (ab * ab).sum(-1)[:, None].clamp_min(1e-9)).clamp(0, 1)
        distance = (rel - u[..., None] * ab[:, None]).norm(dim=-1)
        return (torch.relu(self.radii[person][None, None] - distance) ** 2).sum()


def _f32(array):
    return torch.tensor(np.asarray(array, dtype=np.float32))


def _as_matrices(quaternions):
    q = torch.tensor(np.asarray(quaternions, dtype=np.float64))
    q = q / q.norm(dim=-1, keepdim=True)
    return _quat_matrix(q).numpy()


def _capsule_radii(body) -> np.ndarray:
    """Return a radius per capsule, (C,) metres: the 25th percentile distance of its proxy vertices to the segment."""
    bind = body.bind_transforms[:, :3, 3]
    dominant = body.proxy_skin_indices[np.arange(len(body.proxy_vertices)), np.argmax(body.proxy_skin_weights, 1)]
    radii = []
    for a, b, s0, s1 in CAPSULES:
        i, j = body.joint_index(a), body.joint_index(b)
        p0, p1 = bind[i] + s0 * (bind[j] - bind[i]), bind[i] + s1 * (bind[j] - bind[i])
        owner = i if s1 <= 1.0 else j
        points = body.proxy_vertices[dominant == owner].astype(np.float64)
        ab = p1 - p0
        u = np.clip((points - p0) @ ab / (ab @ ab), 0, 1)
        distance = np.linalg.norm(points - (p0 + u[:, None] * ab), axis=1)
        radii.append(float(np.percentile(distance, 25)) if len(distance) else 0.05)
    return np.array(radii)


def natural_placement(choreo: Choreography, xy_a, xy_b) -> tuple[np.ndarray, float]:
    """Return the placement (centre (2,), heading) keeping A where it stands with B on its own side.

    Parameters
    ----------
    xy_a, xy_b : (2,) float
        Where A and B stand now, metres.
    """
    toward = np.asarray(xy_b, dtype=np.float64) - np.asarray(xy_a, dtype=np.float64)
    angle = float(np.arctan2(toward[1], toward[0]))
    canonical = float(np.arctan2(choreo.xy[1, 1] - choreo.xy[0, 1], choreo.xy[1, 0] - choreo.xy[0, 0]))
    return np.asarray(xy_a, dtype=np.float64).copy(), angle - canonical


class _Problem:
    """The losses of one placed, refined choreography on a set of frames."""

    def __init__(self, bodies, choreo, scene, centre0, heading0):
        step = np.arange(0, choreo.frames, FRAME_STEP)
        contact_frames = np.concatenate([c.frames for c in choreo.contacts]) if choreo.contacts else np.array([], int)
        self.frames = np.unique(np.concatenate([step, contact_frames, [choreo.frames - 1]])).astype(int)
        self.model = _PairModel(bodies, choreo, scene.sdf, self.frames)
        self.choreo, self.bodies = choreo, bodies
        self.centre0, self.heading0 = _f32(centre0), _f32(float(heading0))
        self.basis = _f32(temporal_basis(choreo.frames)[self.frames])
        position = {f: k for k, f in enumerate(self.frames)}
        self.contacts = [(c, torch.tensor([position[f] for f in c.frames])) for c in choreo.contacts]
        zero = torch.zeros(2)
        with torch.no_grad():
            self.clean = []
            for person in range(2):
                r, p = self.model.pose(person, zero, torch.tensor(0.0, dtype=torch.float32))
                self.clean.append(self.model.points(person, r, p, "markers"))
            proxies = []
            for person in range(2):
                r, p = self.model.pose(person, zero, torch.tensor(0.0, dtype=torch.float32))
                proxies.append(self.model.points(person, r, p, "proxy"))
            self.clean_proxy = proxies

    def rigid(self, points, centre, heading):
        c, s = torch.cos(heading), torch.sin(heading)
        x, y = points[..., 0], points[..., 1]
        new_x, new_y = c * x - s * y + centre[..., 0], s * x + c * y + centre[..., 1]
        return torch.stack([new_x, new_y, points[..., 2].expand_as(new_x)], -1)

    def scene_loss(self, markers, proxy, person):
        model = self.model
        margin = torch.where(model.marker_foot, 0.0, MARKER_CLEARANCE_M)
        marker_term = (torch.relu(margin - model.sdf_at(markers)) ** 2).sum()
        keep = ~model.proxy_foot[person]
        proxy_term = (torch.relu(PROXY_CLEARANCE_M - model.sdf_at(proxy[:, keep])) ** 2).sum()
        return (marker_term + proxy_term) / len(self.frames)

    def prior(self, centre, heading):
        return ((centre - self.centre0) ** 2).sum(-1) + (1 - torch.cos(heading - self.heading0))

    def search(self, walkable) -> tuple[np.ndarray, float]:
        """Return the best rigid placement of the clean motion among headings and offsets around the start."""
        headings, centres = [], []
        for turn in np.radians([0, 45, -45, 90, -90, 135, -135, 180]):
            for radius, count in ((0.0, 1), (0.3, 6), (0.6, 8), (1.0, 10)):
                for angle in np.linspace(0, 2 * np.pi, count, endpoint=False):
                    headings.append(float(self.heading0) + turn)
                    centres.append(self.centre0.numpy() + radius * np.array([np.cos(angle), np.sin(angle)]))
        headings_t = _f32(headings)[:, None, None]
        centres_t = _f32(np.array(centres))[:, None, None]
        loss = torch.zeros(len(headings), dtype=torch.float32)
        with torch.no_grad():
            for person in range(2):
                # Every other frame and a third of the proxy are plenty to rank placements.
                markers = self.rigid(self.clean[person][None, ::2], centres_t, headings_t)
                keep = ~self.model.proxy_foot[person]
                proxy = self.rigid(self.clean_proxy[person][None, ::2][:, :, keep][:, :, ::3], centres_t, headings_t)
                inside = torch.relu(MARKER_CLEARANCE_M - self.model.sdf_at(markers)).pow(2).sum((1, 2))
                inside += 3 * torch.relu(PROXY_CLEARANCE_M - self.model.sdf_at(proxy)).pow(2).sum((1, 2))
                loss += WEIGHTS["scene"] * inside / markers.shape[1]
            loss += WEIGHTS["prior"] * self.prior(centres_t[:, 0, 0], headings_t[:, 0, 0])
        standing = [self._standing_xy(np.array(centres), np.array(headings), k) for k in range(2)]
        blocked = ~(walkable.is_walkable(standing[0]) & walkable.is_walkable(standing[1]))
        loss = loss.numpy() + 1e3 * blocked
        best = int(np.argmin(loss))
        return np.array(centres[best]), headings[best], float(loss[best])

    def _standing_xy(self, centres, headings, person):
        x, y = self.choreo.xy[person]
        c, s = np.cos(headings), np.sin(headings)
        return np.column_stack([c * x - s * y + centres[:, 0], s * x + c * y + centres[:, 1]])

    def losses(self, centre, heading, deltas):
        model = self.model
        posed = []
        terms = {k: torch.zeros((), dtype=torch.float32) for k in ("scene", "human", "contact", "feet", "offsets",
                                                                  "markers")}
        for person in range(2):
            delta = torch.einsum("fk,kjc->fjc", self.basis, deltas[person])
            r, p = model.pose(person, centre, heading, delta)
            markers = model.points(person, r, p, "markers")
            proxy = model.points(person, r, p, "proxy")
            clean = self.rigid(self.clean[person], centre, heading)
            posed.append((r, p, markers, proxy))
            terms["scene"] = terms["scene"] + self.scene_loss(markers, proxy, person)
            feet = list(FOOT_MARKER_INDICES)
            terms["feet"] = terms["feet"] + ((markers[:, feet] - clean[:, feet]) ** 2).sum() / len(self.frames)
            terms["markers"] = terms["markers"] + ((markers - clean) ** 2).sum() / len(self.frames)
            terms["offsets"] = terms["offsets"] + (deltas[person] ** 2).sum()
        for person in range(2):
            other = 1 - person
            proxy = posed[person][3][:, ~model.proxy_hand[person]]
            terms["human"] = terms["human"] + model.capsule_penetration(proxy, posed[other][1], other) / len(self.frames)
        for contact, rows in self.contacts:
            palm = model.palm(posed[contact.person][1], contact.side)[rows]
            other = posed[1 - contact.person]
            if contact.target.startswith("palm:"):
                target = model.palm(other[1], contact.target.split(":")[1])[rows]
            else:
                target = other[2][rows, self.bodies[1 - contact.person].marker_names.index(contact.target)]
            terms["contact"] = terms["contact"] + (((palm - target).norm(dim=-1) - contact.gap) ** 2).mean()
        total = sum(WEIGHTS[k] * v for k, v in terms.items()) + WEIGHTS["prior"] * self.prior(centre, heading)
        return total, terms


def place(bodies, choreo: Choreography, scene, xy_a, xy_b, aware: bool = True,
          iterations: int = ITERATIONS) -> Placement:
    """Return the pair's placement in the scene, refined against the scene when ``aware``.

    Parameters
    ----------
    bodies : (BodyModel, BodyModel)
    choreo : Choreography
    scene : SceneGrid
        ``sdf`` and ``walkable`` are used.
    xy_a, xy_b : (2,) float
        Where A and B stand before the interaction, metres.
    aware : bool
        False: the natural placement (A stays, B in front), clean motion, no optimisation.
    iterations : int
        Adam steps of the refinement.
    """
    centre0, heading0 = natural_placement(choreo, xy_a, xy_b)
    if not aware:
        return Placement(centre0, heading0, None, {}, choreo)
    # Without contacts the partners' distance is free: B may also stand closer to A.
    shifts = (0.0,) if choreo.contacts else PARTNER_SHIFTS_M
    best = None
    for shift in shifts:
        shifted = shift_partner(choreo, shift)
        problem = _Problem(bodies, shifted, scene, centre0, heading0)
        found = problem.search(scene.walkable)
        if best is None or found[2] < best[0][2]:
            best = (found, problem, shifted)
    (start_centre, start_heading, _), problem, choreo = best
    centre = _f32(start_centre).requires_grad_(True)
    heading = torch.tensor(float(start_heading), dtype=torch.float32, requires_grad=True)
    deltas = [torch.zeros((BASIS, len(REFINED_JOINTS), 3), dtype=torch.float32, requires_grad=True) for _ in range(2)]
    optimiser = torch.optim.Adam([{"params": [centre, heading], "lr": 0.01}, {"params": deltas, "lr": 0.03}])
    for _ in range(iterations):
        optimiser.zero_grad()
        total, _ = problem.losses(centre, heading, deltas)
        total.backward()
        optimiser.step()
    with torch.no_grad():
        _, terms = problem.losses(centre, heading, deltas)
    basis = temporal_basis(choreo.frames)
    offsets = [np.einsum("tk,kjc->tjc", basis, d.detach().numpy()) for d in deltas]
    return Placement(centre.detach().numpy().copy(), float(heading.detach()), offsets,
                     {k: float(v) for k, v in terms.items()}, choreo)


def placed(placement: Placement, bodies) -> tuple[list, list, np.ndarray, np.ndarray]:
    """Return the choreography in the world: rotations, roots, standing xy (2, 2) and yaws (2,).

    Offsets are right-multiplied onto the refined joints' local rotations; the hips' world
    rotation is turned by the heading; legs are solved again onto the placed, planted feet.
    """
    choreo = placement.choreography
    c, s = np.cos(placement.heading), np.sin(placement.heading)
    turn = np.array([[c, -s], [s, c]])
    turn_q = np.array([np.cos(placement.heading / 2), 0.0, 0.0, np.sin(placement.heading / 2)])
    refined = [bodies[0].joint_index(n) for n in REFINED_JOINTS]
    rotations, roots = [], []
    for person in range(2):
        local = np.array(choreo.rotations[person], dtype=np.float64)
        if placement.offsets is not None:
            local[:, refined] = quat_multiply(local[:, refined], axis_angle_to_quat(placement.offsets[person]))
        local[:, 0] = quat_multiply(np.broadcast_to(turn_q, local[:, 0].shape), local[:, 0])
        root = np.array(choreo.roots[person], dtype=np.float64)
        root[:, :2] = root[:, :2] @ turn.T + placement.centre
        rig, feet = rig_for(bodies[person]), np.array(choreo.feet[person], dtype=np.float64)
        feet[:, :2] = feet[:, :2] @ turn.T + placement.centre
        feet[:, 2] += placement.heading
        planted = {side: rig.foot_world(side, np.repeat(feet[k][None], len(root), axis=0), np.zeros(len(root)))
                   for k, side in enumerate(SIDES)}
        rotations.append(rig.solve_legs(local, root, planted))
        roots.append(root)
    xy = choreo.xy @ turn.T + placement.centre
    return rotations, roots, xy, choreo.yaw + placement.heading
