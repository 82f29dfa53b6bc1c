"""The 67 SSM2 markers (GAMMA / Sitcom-Crafter) placed on anny's body mesh.

Upstream places them on fixed SMPL-X vertices (reference §6). We choose anny
vertices with the same anatomy, by rule, on each body's rest mesh (A-pose,
faces -Y, +X is the body's left):

* **Ray rule** (most markers). A landmark point is built from rest joint
  positions (e.g. the middle of the thigh bone, or the hips' height at the
  hip joint's lateral offset). A ray leaves it in an anatomical direction
  (front -Y, back +Y, lateral = the body's outside on that side, medial, up).
  The marker is the vertex farthest along the ray among those within 2 cm of
  it (the radius grows by 1 cm until some vertex qualifies) and whose dominant
  skinning joint belongs to the named limb segment, so a ray cannot land on
  the other leg or on an arm.
* **Foot rules.** HEE (heel): the foot vertex maximising ``y - z`` (lowest and
  rearmost). TOE: the foot vertex farthest forward (min ``y``), on the toe tips.
  RSTBEEF: the lowest vertex at least ``BALL_LIFT_M`` (1 cm) above the sole within
  3 cm (horizontally) of the toe-base joint: on the skin beside the ball of the
  foot, near the floor in a flat stance (the contact metrics measure each foot
  marker against its own rest height) but never on it.
* **Hand rules.** THMB: ray along the last thumb bone from its joint. FIN: ray
  from the index knuckle along the back-of-hand normal. IWR / OWR: rays from
  the wrist joint towards the thumb / little-finger side.

The table ``_MARKER_RULES`` lists every marker's landmark, direction and
segment. Indices follow upstream's ``SSM2.json`` order; the feet markers are at
``FOOT_MARKER_INDICES`` (RHEE, RTOE, RRSTBEEF, LHEE, LTOE, LRSTBEEF).
"""

import re

import numpy as np

from pipeline.errors import CastError

MARKER_NAMES = (
    "C7", "CLAV", "LANK", "LFWT", "LBAK", "LBCEP", "LBSH", "LBUM", "LBUST", "LCHEECK",
    "LELB", "LELBIN", "LFIN", "LFRM2", "LFTHI", "LFTHIIN", "LHEE", "LIWR", "LKNE", "LKNI",
    "LMT1", "LMT5", "LNWST", "LOWR", "LBWT", "LRSTBEEF", "LSHO", "LTHI", "LTHMB", "LTIB",
    "LTOE", "MBLLY", "RANK", "RFWT", "RBAK", "RBCEP", "RBSH", "RBUM", "RBUSTLO", "RCHEECK",
    "RELB", "RELBIN", "RFIN", "RFRM2", "RFRM2IN", "RFTHI", "RFTHIIN", "RHEE", "RKNE", "RKNI",
    "RMT1", "RMT5", "RNWST", "ROWR", "RBWT", "RRSTBEEF", "RSHO", "RTHI", "RTHMB", "RTIB",
    "RTOE", "STRN", "T8", "LFHD", "LBHD", "RFHD", "RBHD",
)
#: Height of the RSTBEEF markers above the sole, metres.
BALL_LIFT_M = 0.01

#: Indices of RHEE, RTOE, RRSTBEEF, LHEE, LTOE, LRSTBEEF in ``MARKER_NAMES`` (upstream's feet markers).
FOOT_MARKER_INDICES = (47, 60, 55, 16, 30, 25)

_TORSO = ("Hips", "Spine", "Spine1", "Spine2")
_NECK = ("Neck", "Spine2")
_HEAD = ("Head",)


def _side(side):
    return {"L": "Left", "R": "Right"}[side]


def _segment(side, part):
    s = _side(side)
    return {
        "thigh": (f"{s}UpLeg",),
        "hip": (f"{s}UpLeg", "Hips"),
        "knee": (f"{s}UpLeg", f"{s}Leg"),
        "shank": (f"{s}Leg",),
        "ankle": (f"{s}Leg", f"{s}Foot"),
        "foot": (f"{s}Foot", f"{s}ToeBase"),
        "shoulder": (f"{s}Shoulder", f"{s}Arm"),
        "upperarm": (f"{s}Arm",),
        "elbow": (f"{s}Arm", f"{s}ForeArm"),
        "forearm": (f"{s}ForeArm",),
        "wrist": (f"{s}ForeArm", f"{s}Hand"),
        "hand": (f"{s}Hand", f"{s}HandIndex1", f"{s}HandMiddle1", f"{s}HandRing1", f"{s}HandPinky1"),
        "thumb": (f"{s}HandThumb2", f"{s}HandThumb3"),
        "back": ("Spine1", "Spine2", f"{s}Shoulder"),
    }[part]


def _marker_rules():
    """Return {name: (kind, landmark, direction, segment)} for every marker.

    ``landmark`` is a list of (joint short name | "head_centre", weight, offset xyz);
    ``direction`` is a world vector, or a (name, argument) rule resolved from joints.
    """
    rules = {
        "C7": ("ray", [("Neck", 1.0)], (0, 1, 0.15), _NECK),
        "CLAV": ("ray", [("Neck", 1.0, (0, 0, -0.03))], (0, -1, 0), _NECK),
        "MBLLY": ("ray", [("Spine", 0.5), ("Spine1", 0.5)], (0, -1, 0), _TORSO),
        "STRN": ("ray", [("Spine2", 1.0)], (0, -1, 0), _TORSO),
        "T8": ("ray", [("Spine1", 0.5), ("Spine2", 0.5)], (0, 1, 0), _TORSO),
    }
    for side, sign in (("L", 1.0), ("R", -1.0)):
        s = _side(side)
        lateral = (sign, 0, 0)
        seg = lambda part, side=side: _segment(side, part)  # noqa: E731
        rules.update({
            f"{side}ANK": ("ray", [(f"{s}Foot", 1.0)], lateral, seg("ankle")),
            f"{side}FWT": ("ray", [("Hips", 0.4), (f"{s}UpLeg", 0.6, (0, 0, 0.09))], (0.3 * sign, -1, 0), _TORSO + seg("hip")),
            f"{side}BWT": ("ray", [("Hips", 0.6), (f"{s}UpLeg", 0.4, (0, 0, 0.09))], (0, 1, 0), _TORSO + seg("hip")),
            f"{side}NWST": ("ray", [("Spine", 0.6), ("Spine1", 0.4), (f"{s}UpLeg", 0.0, (0.06 * sign, 0, 0))], (0.7 * sign, -1, 0), _TORSO),
            f"{side}BAK": ("ray", [("Spine2", 0.5), (f"{s}Arm", 0.5, (0, 0, -0.04))], (0, 1, 0), seg("back")),
            f"{side}BSH": ("ray", [(f"{s}Shoulder", 0.35), (f"{s}Arm", 0.65)], (0, 1, 0.3), seg("shoulder") + ("Spine2",)),
            f"{side}SHO": ("ray", [(f"{s}Arm", 1.0)], (0, 0, 1), seg("shoulder")),
            f"{side}BCEP": ("ray", [(f"{s}Arm", 0.5), (f"{s}ForeArm", 0.5)], (0, -1, 0), seg("upperarm")),
            f"{side}ELB": ("ray", [(f"{s}ForeArm", 1.0)], ("perpendicular", (s + "Arm", s + "ForeArm", (0, 1, 0))), seg("elbow")),
            f"{side}ELBIN": ("ray", [(f"{s}ForeArm", 1.0)], ("perpendicular", (s + "Arm", s + "ForeArm", (-sign, 0, 0))), seg("elbow")),
            f"{side}FRM2": ("ray", [(f"{s}ForeArm", 0.5), (f"{s}Hand", 0.5)], ("perpendicular", (s + "ForeArm", s + "Hand", lateral)), seg("forearm")),
            f"{side}FRM2IN": ("ray", [(f"{s}ForeArm", 0.5), (f"{s}Hand", 0.5)], ("perpendicular", (s + "ForeArm", s + "Hand", (-sign, 0, 0))), seg("forearm")),
            f"{side}IWR": ("ray", [(f"{s}Hand", 1.0)], ("perpendicular", (s + "ForeArm", s + "Hand", ("between", s + "HandPinky1", s + "HandThumb1"))), seg("wrist")),
            f"{side}OWR": ("ray", [(f"{s}Hand", 1.0)], ("perpendicular", (s + "ForeArm", s + "Hand", ("between", s + "HandThumb1", s + "HandPinky1"))), seg("wrist")),
            f"{side}FIN": ("ray", [(f"{s}HandIndex1", 0.7), (f"{s}HandMiddle1", 0.3)], ("back_of_hand", (s, sign)), seg("hand")),
            f"{side}THMB": ("ray", [(f"{s}HandThumb3", 1.0)], ("between", s + "HandThumb2", s + "HandThumb3"), seg("thumb")),
            f"{side}FTHI": ("ray", [(f"{s}UpLeg", 0.55), (f"{s}Leg", 0.45)], (0, -1, 0), seg("thigh")),
            f"{side}FTHIIN": ("ray", [(f"{s}UpLeg", 0.7), (f"{s}Leg", 0.3)], (-0.8 * sign, -1, 0), seg("thigh")),
            f"{side}THI": ("ray", [(f"{s}UpLeg", 0.5), (f"{s}Leg", 0.5)], lateral, seg("thigh")),
            f"{side}BUM": ("ray", [(f"{s}UpLeg", 1.0, (0, 0, -0.02))], (0, 1, 0), seg("hip")),
            f"{side}KNE": ("ray", [(f"{s}Leg", 1.0)], lateral, seg("knee")),
            f"{side}KNI": ("ray", [(f"{s}Leg", 1.0)], (-sign, 0, 0), seg("knee")),
            f"{side}TIB": ("ray", [(f"{s}Leg", 0.5), (f"{s}Foot", 0.5)], (0, -1, 0), seg("shank")),
            f"{side}MT1": ("ray", [(f"{s}ToeBase", 1.0)], (-sign, 0, 0), seg("foot")),
            f"{side}MT5": ("ray", [(f"{s}ToeBase", 1.0, (0, 0.02, 0))], lateral, seg("foot")),
            f"{side}HEE": ("heel", [], None, seg("foot")),
            f"{side}TOE": ("toe", [], None, seg("foot")),
            f"{side}RSTBEEF": ("ball", [(f"{s}ToeBase", 1.0)], None, seg("foot")),
            f"{side}FHD": ("ray", [("head_centre", 1.0)], (0.45 * sign, -0.8, 0.5), _HEAD),
            f"{side}BHD": ("ray", [("head_centre", 1.0)], (0.45 * sign, 0.8, 0.5), _HEAD),
            f"{side}CHEECK": ("ray", [("head_centre", 1.0, (0, 0, -0.05))], (0.55 * sign, -0.85, 0), _HEAD),
        })
    rules["RBUSTLO"] = ("ray", [("Spine2", 0.55), ("RightArm", 0.45, (0, 0, -0.1))], (0, -1, 0), _TORSO)
    rules["LBUST"] = ("ray", [("Spine2", 0.55), ("LeftArm", 0.45, (0, 0, -0.06))], (0, -1, 0), _TORSO)
    return rules


_MARKER_RULES = _marker_rules()


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def marker_vertex_ids(vertices, skin_indices, skin_weights, joint_positions, joint_names):
    """Return the body vertex of each SSM2 marker, by the rules in this module's docstring.

    Parameters
    ----------
    vertices : (V, 3) float
        Rest body mesh, metres (A-pose, faces -Y).
    skin_indices, skin_weights : (V, K) int, (V, K) float
    joint_positions : (J, 3) float
        Rest joint positions, metres.
    joint_names : list[str]
        J short joint names (``Hips``, ``LeftFoot``, ...).

    Returns
    -------
    (67,) int32
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    index = {name: i for i, name in enumerate(joint_names)}
    dominant = np.asarray(skin_indices)[np.arange(len(vertices)), np.argmax(skin_weights, axis=1)]
    head = joint_positions[index["Head"]]
    top = vertices[dominant == index["Head"], 2].max()
    head_centre = np.array([head[0], head[1], head[2] + 0.45 * (top - head[2])])

    def point(name):
        return head_centre if name == "head_centre" else joint_positions[index[name]]

    def resolve(direction):
        if not isinstance(direction[0], str):
            return _unit(direction)
        rule, argument = direction[0], direction[1:]
        if rule == "between":
            return _unit(point(argument[1]) - point(argument[0]))
        if rule == "perpendicular":
            start, stop, wanted = argument[0]
            axis = _unit(point(stop) - point(start))
            wanted = resolve(wanted)
            return _unit(wanted - np.dot(wanted, axis) * axis)
        if rule == "back_of_hand":
            s, sign = argument[0]
            along = point(s + "HandMiddle1") - point(s + "Hand")
            across = point(s + "HandIndex1") - point(s + "HandPinky1")
            normal = _unit(np.cross(along, across))
            # The back of the hand faces outwards and up in anny's A-pose.
            return normal if np.dot(normal, [sign, 0.0, 1.0]) > 0 else -normal
        raise CastError(f"unknown marker direction rule {rule!r}", where="markers")

    ids = []
    for name in MARKER_NAMES:
        kind, landmark_terms, direction, segment = _MARKER_RULES[name]
        candidates = np.flatnonzero(np.isin(dominant, [index[j] for j in segment]))
        if not len(candidates):
            # A mitten hand (a brought rig without finger bones): the finger segments are the hand's.
            segment = tuple({re.sub(r"Hand(Thumb|Index|Middle|Ring|Pinky)\d$", "Hand", j) for j in segment})
            candidates = np.flatnonzero(np.isin(dominant, [index[j] for j in segment]))
        if not len(candidates):
            raise CastError(f"no vertex is weighted to {', '.join(segment)}, where marker {name} goes", "markers")
        if kind == "heel":
            v = vertices[candidates]
            ids.append(candidates[np.argmax(v[:, 1] - v[:, 2])])
            continue
        if kind == "toe":
            ids.append(candidates[np.argmin(vertices[candidates, 1])])
            continue
        landmark = np.zeros(3)
        for term in landmark_terms:
            joint, weight = term[0], term[1]
            offset = np.asarray(term[2] if len(term) > 2 else (0.0, 0.0, 0.0))
            landmark += weight * point(joint) + offset
        if kind == "ball":
            horizontal = np.linalg.norm(vertices[candidates, :2] - landmark[:2], axis=1)
            near = candidates[horizontal < 0.03]
            # On the skin beside the ball, 1 cm above the sole like a worn marker: a sole
            # vertex sits exactly on the floor and would read as inside it half the time.
            lifted = near[vertices[near, 2] >= vertices[candidates, 2].min() + BALL_LIFT_M]
            ids.append(lifted[np.argmin(vertices[lifted, 2])])
            continue
        ray = resolve(direction)
        relative = vertices[candidates] - landmark
        along = relative @ ray
        across = np.linalg.norm(relative - along[:, None] * ray, axis=1)
        for radius in np.arange(0.02, 0.2, 0.01):
            hit = (along > 0) & (across < radius)
            if hit.any():
                ids.append(candidates[np.flatnonzero(hit)[np.argmax(along[hit])]])
                break
        else:
            raise CastError(f"no vertex found for marker {name}", where="markers")
    return np.asarray(ids, dtype=np.int32)
