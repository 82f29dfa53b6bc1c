"""Map a user rig's joints onto our skeleton's (anny's mixamo rig, short names ``Hips``, ``LeftUpLeg``).

Names are read by convention, so common rigs map without a map file: Mixamo
(``mixamorig:LeftUpLeg``), game-engine/Unreal (``pelvis``, ``thigh_l``, ``calf_l``, ``ball_l``,
``index_01_l``), Blender/Rigify (``thigh.L``, ``shin.L``, ``DEF-upper_arm.L``, ``f_index.01.L``) and
spelled-out sides (``LeftThigh``, ``l_forearm``). The spine and neck are found by structure:
the joints between the hips and the head become ``Spine``, ``Spine1``, ``Spine2`` (first, middle,
last) and ``Neck``. A user map (``--map``) names joints the conventions miss; it wins.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from pipeline.errors import CastError

SIDES = ("Left", "Right")
FINGERS = ("Thumb", "Index", "Middle", "Ring", "Pinky")
#: Our joints a brought rig must have (per side where sided); the others are placed from ours.
REQUIRED = ("Hips", "Head") + tuple(f"{side}{part}" for side in SIDES
                                     for part in ("Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot"))
#: Structural joints: found on the path from the hips to the head.
SPINE = ("Spine", "Spine1", "Spine2")
#: Part words per sided joint of ours (lower case, separators removed).
PART_WORDS = {
    "Shoulder": ("shoulder", "clavicle", "collar", "clav", "collarbone"),
    "Arm": ("arm", "upperarm", "uparm", "humerus"),
    "ForeArm": ("forearm", "lowerarm", "elbow", "radius"),
    "Hand": ("hand", "wrist"),
    "UpLeg": ("upleg", "thigh", "upperleg", "femur"),
    "Leg": ("leg", "calf", "shin", "lowerleg", "knee", "tibia"),
    "Foot": ("foot", "ankle"),
    "ToeBase": ("toebase", "toe", "toes", "ball"),
}
FINGER_WORDS = {"Thumb": ("thumb",), "Index": ("index", "pointer"), "Middle": ("middle",),
                "Ring": ("ring",), "Pinky": ("pinky", "little", "small")}
HIPS_WORDS = ("hips", "pelvis", "hip")
HEAD_WORDS = ("head",)
#: Helper bones that never stand for one of our joints (their weights follow their parent).
HELPER = re.compile(r"twist|roll|end$|_end|nub|ik|pole|target|socket|weapon|prop|attach|corrective|helper|jaw|eye")
_PREFIXES = re.compile(r"^(def|org|mch|bip\d*|bn|b|jnt|j|bone|character\d*|mixamorig\d*|skeleton|rig)[_\-. :]+",
                       re.IGNORECASE)
_SIDE_PATTERNS = (
    (re.compile(r"^(left|l)[_\-. ]+"), "Left"), (re.compile(r"[_\-. ]+(left|l)$"), "Left"),
    (re.compile(r"^(right|r)[_\-. ]+"), "Right"), (re.compile(r"[_\-. ]+(right|r)$"), "Right"),
)


def our_short_name(name: str) -> str:
    """Return our short joint name for ``mixamorig:Hips``, ``mixamorig_Hips`` or ``Hips``."""
    name = name.rsplit("/", 1)[-1].rsplit(":", 1)[-1]
    return name[len("mixamorig_"):] if name.startswith("mixamorig_") else name


def _read_side(name: str) -> tuple[str | None, str]:
    """Return (``Left``/``Right``/None, the rest of the name in lower case)."""
    bare = name.rsplit("|", 1)[-1].rsplit(":", 1)[-1]
    for _ in range(2):
        bare = _PREFIXES.sub("", bare)
    for camel, side in (("Left", "Left"), ("Right", "Right")):
        if bare.startswith(camel) and len(bare) > len(camel) and not bare[len(camel)].islower():
            return side, bare[len(camel):].lower()
    lower = bare.lower()
    for _ in range(2):
        lower = _PREFIXES.sub("", lower)
    for pattern, side in _SIDE_PATTERNS:
        if pattern.search(lower):
            return side, pattern.sub("", lower)
    match = re.match(r"^([lr])(?=[A-Z])", bare)
    if match:
        return ("Left" if match.group(1) == "l" else "Right"), bare[1:].lower()
    return None, lower


def convention_name(name: str) -> str | None:
    """Return our short joint name a rig joint stands for by naming convention, or None.

    ``thigh_l`` -> ``LeftUpLeg``, ``DEF-f_index.01.R`` -> ``RightHandIndex1``,
    ``mixamorig:Spine`` -> None (spine joints are found by structure).
    """
    side, rest = _read_side(name)
    for _ in range(2):
        rest = _PREFIXES.sub("", rest)
    if HELPER.search(rest):
        return None
    word = re.sub(r"[_\-. ]", "", rest)
    digits = re.search(r"(\d+)$", word)
    number = int(digits.group(1)) if digits else None
    word = word[:digits.start()] if digits else word
    if side is None:
        if word in HIPS_WORDS:
            return "Hips"
        if word in HEAD_WORDS:
            return "Head"
        return None
    stem = re.sub(r"^(hand|f)(?=thumb|index|pointer|middle|ring|pinky|little|small)", "", word)
    for finger, words in FINGER_WORDS.items():
        if stem in words:
            return f"{side}Hand{finger}{number}" if number in (1, 2, 3) else None
    for part, words in PART_WORDS.items():
        if word in words and (number in (None, 0, 1) or part == "ToeBase"):
            return f"{side}{part}"
    return None


def parse_joint_map(text: str, where: str = "--map") -> dict[str, str]:
    """Return ``{our joint: rig joint}`` from a JSON file's path or ``ours=theirs`` pairs.

    ``"Hips=pelvis,LeftUpLeg=thigh_l"`` or ``map.json`` holding ``{"Hips": "pelvis"}``; our
    names may be spelt ``mixamorig:Hips``, ``mixamorig_Hips`` or ``Hips``.
    """
    text = text.strip()
    if not text:
        return {}
    if "=" not in text:
        try:
            mapping = json.loads(Path(text).read_text())
        except (OSError, ValueError, UnicodeDecodeError) as error:
            raise CastError(f"cannot read the joint map ({error.__class__.__name__}); give a JSON object like "
                            '{"Hips": "pelvis"} or pairs like "Hips=pelvis,LeftUpLeg=thigh_l"', where) from None
        if not isinstance(mapping, dict) or not all(isinstance(v, str) for v in mapping.values()):
            raise CastError('the joint map must be a JSON object of our joint names to rig joint names, '
                            'like {"Hips": "pelvis"}', where)
    else:
        mapping = {}
        for pair in filter(None, (p.strip() for p in text.split(","))):
            ours, _, theirs = pair.partition("=")
            if not ours.strip() or not theirs.strip():
                raise CastError(f"joint map entry {pair!r} is not ours=theirs (example: Hips=pelvis)", where)
            mapping[ours.strip()] = theirs.strip()
    return {our_short_name(ours): theirs for ours, theirs in mapping.items()}


def _chain(parents, start, end) -> list[int] | None:
    """Return the joints from ``start`` down to ``end`` (both included), or None when ``end`` is not below."""
    path = [end]
    while path[-1] != start:
        if parents[path[-1]] < 0:
            return None
        path.append(int(parents[path[-1]]))
    return path[::-1]


def map_joints(names, parents, user_map: dict[str, str] | None = None, our_names=None,
               where: str = "rig") -> dict[str, int]:
    """Return ``{our short joint name: rig joint index}`` for every joint of ours the rig has.

    Parameters
    ----------
    names : sequence of str
        J rig joint names.
    parents : (J,) int
        Parent index per rig joint, -1 for roots.
    user_map : dict[str, str], optional
        Our short name -> rig joint name; wins over conventions.
    our_names : sequence of str
        Our short joint names (those a map may name).
    where : str
        The file, for errors.

    Raises
    ------
    CastError
        A map names a joint that is not in the rig or not ours, two of ours take one rig joint,
        or a joint of ``REQUIRED`` is missing (the error lists them and the rig's names).
    """
    names = list(names)
    lookup = {name: i for i, name in enumerate(names)}
    for name in names:
        lookup.setdefault(name.rsplit(":", 1)[-1], names.index(name))
    mapping: dict[str, int] = {}
    for index, name in enumerate(names):
        ours = convention_name(name)
        if ours is None:
            continue
        held = mapping.get(ours)
        # Two candidates (``foot_l`` and a stray ``foot_l_001``): the one higher in the hierarchy.
        if held is None or _chain(parents, index, held) is not None:
            mapping[ours] = index
    for ours, theirs in (user_map or {}).items():
        if our_names is not None and ours not in our_names:
            raise CastError(f"the joint map names {ours!r}, which is not one of our joints "
                            f"({', '.join(our_names[:8])}, ...)", where)
        if theirs not in lookup:
            raise CastError(f"the joint map sends {ours} to {theirs!r}, which is not a joint of the rig "
                            f"(it has {', '.join(names[:12])}{', ...' if len(names) > 12 else ''})", where)
        mapping = {k: v for k, v in mapping.items() if v != lookup[theirs]}
        mapping[ours] = lookup[theirs]
    missing_required = [name for name in ("Hips", "Head") if name not in mapping]
    if not missing_required:
        _map_spine(parents, mapping, user_map or {})
    missing = [name for name in REQUIRED if name not in mapping]
    if missing:
        unread = [name for i, name in enumerate(names) if i not in mapping.values()]
        raise CastError(f"the rig lacks joints we need, or names them in a way we do not read: {', '.join(missing)}; "
                        f"its joints we did not read are {', '.join(unread[:24])}{', ...' if len(unread) > 24 else ''}. "
                        f'Pass --map "{missing[0]}=<rig joint>,..." (or a JSON file) naming them', where)
    taken: dict[int, str] = {}
    for ours, index in mapping.items():
        if index in taken:
            raise CastError(f"rig joint {names[index]!r} stands for both {taken[index]} and {ours}; "
                            "fix the joint map", where)
        taken[index] = ours
    _check_structure(parents, mapping, names, where)
    return mapping


def _map_spine(parents, mapping, user_map) -> None:
    """Add ``Spine``, ``Spine1``, ``Spine2`` and ``Neck`` from the joints between the hips and the head."""
    chain = _chain(parents, mapping["Hips"], mapping["Head"])
    if chain is None:
        return
    between = chain[1:-1]
    if not between:
        return
    shoulders = [mapping[f"{side}Shoulder"] if f"{side}Shoulder" in mapping else mapping.get(f"{side}Arm")
                 for side in SIDES]
    # The neck is what lies above the joint the shoulders hang from.
    branch = next((j for j in reversed(between) if all(s is not None and _chain(parents, j, s) for s in shoulders)),
                  between[-1])
    spine = between[:between.index(branch) + 1]
    neck = between[between.index(branch) + 1:]
    picks = {"Spine": spine[0], "Spine2": spine[-1]} if len(spine) > 1 else {"Spine": spine[0]}
    if len(spine) > 2:
        picks["Spine1"] = spine[len(spine) // 2]
    if neck:
        picks["Neck"] = neck[0]
    for ours, index in picks.items():
        if ours not in user_map and index not in mapping.values():
            mapping[ours] = index


def _check_structure(parents, mapping, names, where) -> None:
    """Raise when mapped joints do not hang as a humanoid's (a leg under the head, an arm under a leg)."""
    expect = [("Hips", f"{side}{part}") for side in SIDES for part in ("UpLeg", "Arm")] + [("Hips", "Head")]
    expect += [(f"{side}{a}", f"{side}{b}") for side in SIDES
               for a, b in (("UpLeg", "Leg"), ("Leg", "Foot"), ("Arm", "ForeArm"), ("ForeArm", "Hand"))]
    for upper, lower in expect:
        if _chain(parents, mapping[upper], mapping[lower]) is None:
            raise CastError(f"rig joint {names[mapping[lower]]!r} ({lower}) does not hang below "
                            f"{names[mapping[upper]]!r} ({upper}); the rig is not a humanoid we can map, or the "
                            "joint map swaps joints", where)
