"""The interaction library: what two people can do together, and text -> interaction by meaning.

Each interaction has several English phrasings; an order's text is matched to the nearest
phrasing by cosine similarity of all-MiniLM-L6-v2 sentence embeddings (the paper retrieves
with CLIP, which ships no weights here). Tempo and intensity come from adverbs in the text.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pipeline.errors import MotionError

#: Palm-to-palm distance when two hands touch (two half hand thicknesses), metres.
PALM_GAP_M = 0.03
#: Palm-to-skin distance when a hand rests on the partner's body (marker to palm centre), metres.
SKIN_GAP_M = 0.02
#: Palm centre to the partner's back or chest when the whole hand lies on it (hug, an arm around
#: the shoulders): the fingers curl onto the body, metres.
HUG_GAP_M = 0.045
#: Palm centre to the chest in a push: the wrist stays straight, so the fingertips touch first, metres.
PUSH_GAP_M = 0.08
#: Mouth to mouth (between the cheek markers) in a kiss on the lips, and mouth to cheek marker on the cheek, metres.
KISS_GAP_M = 0.085
CHEEK_KISS_GAP_M = 0.035
#: Palm centre to the partner's waist marker in a tickle: the fingers point at it and their tips touch, metres.
TICKLE_GAP_M = 0.13
#: Palm centre to the receiver's cheek marker when a punch lands: half the hand's wrist-to-knuckle length
#: (0.10-0.115 m on our bodies) and the folded fingers in front of the knuckles, metres.
PUNCH_GAP_M = 0.075
#: Pelvis to pelvis in a punch: the fist lands on the face with the arm all but straight, metres.
PUNCH_DISTANCE_M = 0.72
#: Toe marker to the partner's shin marker in a kick, metres.
KICK_GAP_M = 0.04


@dataclass(frozen=True)
class ContactSpec:
    """One contact an interaction makes: what of one partner touches what of the other, how close, when.

    The choreography aims the limb at this target and the contact enforcement, the placement
    and the contact check hold it there: this declaration is the only one.

    Attributes
    ----------
    person : {0, 1}
        Whose limb touches: 0 the first partner (A, the actor), 1 the other (B).
    side : {"Left", "Right"}
        Which hand (or foot) of ``person``; for a mouth, the side the head turns to (unused).
    target : str
        The partner's point: ``palm:Left`` / ``palm:Right`` (its palm), ``mouth`` (between its
        cheek markers) or one of its 67 marker names (``LBSH``).
    gap : float
        Distance the touching point keeps from the target, metres.
    limb : {"palm", "mouth", "toe"}
        What touches: the palm on ``side`` (placed by arm IK), the mouth (a kiss) or the toe
        marker on ``side`` (a kick).
    normal : {"out", "back", "front", "up", "side"} or None
        Which way off a marker target the gap is kept, in the partner's frame: away from its
        chest (Spine2) through the marker (round the back in a hug), behind it, in front of it,
        above, or out to the side the marker is on (``L...`` markers to its left);
        None for palm and mouth targets (along the line between the two points) and for a
        mouth on a marker (a kiss on the cheek).
    when : {"hold", "key", "first"}
        Which frames the contact holds: every frame its hold weight is full (a hug), only the
        interaction's key frame (a slap's hit), or the first full frame from the key frame on
        (a pat's touch).
    facing : {"both", "target", "none"}
        Which palms turn to face what they touch: ``both`` (the palm faces its target; a
        partner's palm target faces it back), ``target`` (only the partner's palm: a block
        facing a fist) or ``none`` (fingertips touch: a tickle).
    """

    person: int
    side: str
    target: str
    gap: float
    limb: str = "palm"
    normal: str | None = None
    when: str = "hold"
    facing: str = "both"


def _hands(person, pairs, target_gap, normal=None, when="hold", facing="both"):
    """Return one ContactSpec per (side, target) of ``pairs``, all with the same gap, normal, timing and facing."""
    return tuple(ContactSpec(person, side, target, target_gap, normal=normal, when=when, facing=facing)
                 for side, target in pairs)


#: Below this cosine similarity an order's text names no interaction we know. Calibrated by
#: bench/labels.py on its own set (bench/scenarios/interaction_calibration.py: 46 paraphrases, 24
#: unrelated texts; plateau 0.478-0.487 at 89 % right), not on the tests' texts.
SIMILARITY_THRESHOLD = 0.48


@dataclass(frozen=True)
class InteractionSpec:
    """One library interaction.

    Attributes
    ----------
    name : str
    phrasings : tuple of str
        Descriptions matched against order texts.
    distance_m : float
        Pelvis-to-pelvis distance while interacting, metres.
    layout : {"face", "side"}
        Face to face, or side by side facing the same way (the partner on the first one's left).
    duration_s : float
        Length at tempo 1, seconds.
    variants : tuple of (str, tuple of str)
        Named variants and the words of an order's text that pick them (``("cheek", ("cheek",))``).
    variant : str
        The variant a match picked ("" for the plain interaction).
    mutual : bool
        Both do it to each other (a hug: they meet halfway); False: one does it to the other
        (a slap: the actor comes to the receiver). Orders' roles, when given, decide instead.
    contacts : tuple of ContactSpec
        What touches what (:class:`ContactSpec`).
    variant_contacts : tuple of (str, tuple of ContactSpec)
        A variant's own contacts, replacing ``contacts`` when it is picked.
    from_down : bool
        B may be sitting, lying, kneeling or crouching: it gets up during the interaction
        (helped up); otherwise both must stand, unless ``seated_ok``.
    seated_ok : bool
        Either partner may do it sitting, lying, kneeling or crouching, and stays so (talking):
        ``pipeline.motion.seated_pair``.
    seated_receiver : bool
        A sitting receiver takes it in its seat (a kiss, a cup handed down, a pat on the shoulder,
        a wave or a bow it nods to): it stays seated and the standing actor comes up and bends
        to reach it (``pipeline.motion.seated_pair``). False: a seated receiver is got up first
        (a hug, a handshake, a high five, a hit: done on one's feet).
    seated_actor : bool
        A sitting actor does it from its seat (a cup handed over from the sofa): it stays seated,
        the standing receiver comes up to it and bends to take it (``pipeline.motion.seated_pair``).
        False: a seated actor is got up first.
    seated_beside : bool
        Two sitting side by side do it in their seats (a kiss on the cheek, a hug, an arm round the
        shoulders, hands held: ``pipeline.motion.seated_beside``); False: they get up first.
    carries_m : float
        Seen from this far, metres: partners farther apart than ``distance_m`` but within this, in
        sight of each other, do it from where they are, turned to face (a wave across a room:
        ``pipeline.motion.seated_pair.seen_from_afar``); 0: always done within reach.
    receiver_head : bool
        The receiver's head keeps the clip's own pose (a hit's recoil, a look down at a kicked
        shin): the gaze pass (``pipeline.motion.gaze``) leaves it, so a cheek hit stays hit.
    """

    name: str
    phrasings: tuple
    distance_m: float
    layout: str
    duration_s: float
    variants: tuple = ()
    variant: str = ""
    mutual: bool = True
    contacts: tuple = ()
    variant_contacts: tuple = ()
    from_down: bool = False
    seated_ok: bool = False
    seated_receiver: bool = False
    seated_actor: bool = False
    seated_beside: bool = False
    carries_m: float = 0.0
    receiver_head: bool = False

    @property
    def touches(self) -> tuple:
        """Return the contacts of the picked variant (its own, if it declares any), tuple of ContactSpec."""
        return dict(self.variant_contacts).get(self.variant, self.contacts)


LIBRARY = (
    InteractionSpec("hug", ("the two people hug each other", "they embrace", "one person hugs the other tightly",
                            "they give each other a warm hug", "they hold each other in their arms", "they hug", "hugs"),
                    0.46, "face", 4.0, seated_beside=True,
                    contacts=_hands(0, (("Right", "LBSH"), ("Left", "RBSH")), HUG_GAP_M, "out")
                    + _hands(1, (("Right", "LBAK"), ("Left", "RBAK")), HUG_GAP_M, "out")),
    InteractionSpec("handshake", ("they shake hands", "one person shakes the other's hand",
                                  "they greet each other with a handshake", "they make a deal and shake on it"),
                    0.68, "face", 3.5,
                    contacts=(ContactSpec(0, "Right", "palm:Right", PALM_GAP_M),)),
    InteractionSpec("talk", ("they talk to each other", "they have a conversation", "they exchange a few words",
                             "one person tells the other a story", "they chat and gesture", "they argue"),
                    1.05, "face", 4.5, seated_ok=True),
    InteractionSpec("high_five", ("they high five", "they give each other a high five", "they slap hands in the air",
                                  "they celebrate with a high-five"), 0.8, "face", 3.0,
                    contacts=(ContactSpec(0, "Right", "palm:Right", PALM_GAP_M, when="key"),)),
    InteractionSpec("wave", ("they wave at each other", "one person waves hello", "they wave goodbye",
                             "they greet each other from a distance by waving"), 1.35, "face", 3.5,
                    seated_receiver=True, seated_actor=True, carries_m=6.0),
    InteractionSpec("punch", ("one person punches the other", "they fight", "one throws a punch and the other blocks it",
                              "they box each other", "one person hits the other"), PUNCH_DISTANCE_M, "face", 3.5, mutual=False,
                    contacts=(ContactSpec(0, "Right", "LCHEECK", PUNCH_GAP_M, normal="front", when="key",
                                          facing="none"),), receiver_head=True),
    InteractionSpec("slap", ("one person slaps the other", "one slaps the other across the face",
                             "a slap in the face"), 0.62, "face", 3.0, mutual=False, receiver_head=True,
                    contacts=(ContactSpec(0, "Right", "LCHEECK", SKIN_GAP_M, normal="side", when="key"),)),
    InteractionSpec("push", ("one person pushes the other", "one shoves the other away", "they push each other"),
                    0.68, "face", 3.0, mutual=False, receiver_head=True,
                    contacts=_hands(0, (("Right", "LBUST"), ("Left", "RBUSTLO")), PUSH_GAP_M, "front")),
    InteractionSpec("dance", ("they dance together", "they dance holding hands", "they sway to the music together",
                              "a waltz"), 0.72, "face", 5.0,
                    contacts=_hands(0, (("Right", "palm:Left"), ("Left", "palm:Right")), PALM_GAP_M)),
    InteractionSpec("bow", ("they bow to each other", "one person bows", "they bow politely",
                            "they greet each other with a bow"), 1.3, "face", 3.5, seated_receiver=True),
    InteractionSpec("hold_hands", ("they hold hands", "they stand hand in hand", "one takes the other's hand",
                                   "they hold each other's hand"), 0.5, "side", 4.0, seated_beside=True,
                    contacts=(ContactSpec(0, "Left", "palm:Right", PALM_GAP_M),)),
    InteractionSpec("pat_shoulder", ("one person pats the other on the shoulder", "one comforts the other",
                                     "one consoles the other with a hand on the shoulder",
                                     "one puts a hand on the other's shoulder", "one cheers the other up"),
                    0.62, "face", 4.0, mutual=False, seated_receiver=True,
                    contacts=(ContactSpec(0, "Right", "LSHO", SKIN_GAP_M, normal="up", when="first"),)),
    InteractionSpec("photo", ("they take a photo together", "they take a selfie", "they pose for a picture together",
                              "they take a picture of themselves"), 0.6, "side", 4.0,
                    contacts=(ContactSpec(0, "Left", "RBSH", HUG_GAP_M, normal="back"),
                              ContactSpec(1, "Right", "LBAK", HUG_GAP_M, normal="back"))),
    InteractionSpec("twirl", ("one person twirls the other", "one spins the other under a raised arm",
                              "one twirls the other around", "one turns once under the other's raised hand"),
                    0.65, "face", 4.5, mutual=False,
                    contacts=(ContactSpec(0, "Right", "palm:Left", PALM_GAP_M),)),
    InteractionSpec("kiss", ("they kiss", "one person kisses the other", "they kiss on the lips", "they share a kiss",
                             "one kisses the other on the cheek", "a peck on the cheek"), 0.42, "face", 3.5,
                    seated_receiver=True, seated_beside=True, variants=(("cheek", ("cheek",)),),
                    contacts=(ContactSpec(0, "Right", "mouth", KISS_GAP_M, limb="mouth"),),
                    variant_contacts=(("cheek", (ContactSpec(0, "Right", "LCHEECK", CHEEK_KISS_GAP_M, limb="mouth"),
                                                 ContactSpec(0, "Right", "LSHO", SKIN_GAP_M, normal="up"))),)),
    InteractionSpec("kick", ("one person kicks the other", "one kicks the other in the shin",
                             "one kicks the other's leg", "a kick to the leg"), 0.78, "face", 3.0, mutual=False,
                    receiver_head=True,
                    contacts=(ContactSpec(0, "Right", "LTIB", KICK_GAP_M, limb="toe", when="key"),)),
    InteractionSpec("tickle", ("one person tickles the other", "one tickles the other's sides",
                               "one tickles the other until they laugh"), 0.5, "face", 3.5, mutual=False,
                    contacts=_hands(0, (("Right", "LNWST"), ("Left", "RNWST")), TICKLE_GAP_M, "front", facing="none")),
    InteractionSpec("side_hug", ("one puts an arm around the other's shoulders", "a hug from the side",
                                 "one holds the other close from the side", "one wraps an arm around the other"),
                    0.56, "side", 4.5, mutual=False, seated_beside=True,
                    contacts=(ContactSpec(0, "Left", "LSHO", SKIN_GAP_M, normal="up"),)),
    InteractionSpec("hand_over", ("one hands the other something", "one gives the other an object",
                                  "one passes something to the other", "one hands the other a cup",
                                  "one hands over the keys"),
                    0.68, "face", 3.5, mutual=False, seated_receiver=True, seated_actor=True,
                    contacts=(ContactSpec(0, "Right", "palm:Right", PALM_GAP_M + 0.02),)),
    InteractionSpec("help_up", ("one helps the other up", "one pulls the other to their feet",
                                "one helps the other stand up", "one gives the other a hand up",
                                "one helps the other to their feet"), 0.6, "face", 4.5, mutual=False, from_down=True,
                    contacts=(ContactSpec(0, "Right", "palm:Right", PALM_GAP_M),)),
)
BY_NAME = {spec.name: spec for spec in LIBRARY}

_FAST = ("quick", "fast", "brief", "hurried", "rapid", "short")
_SLOW = ("slow", "long", "lingering", "leisurely", "calm", "warm", "tender")
_STRONG = ("hard", "angr", "fierce", "violent", "tight", "strong", "furious", "enthusiastic", "excited", "wild")
_SOFT = ("gentl", "soft", "light", "shy", "tired", "weak", "timid", "polite")


@dataclass(frozen=True)
class Match:
    """An order text matched to the library.

    Attributes
    ----------
    spec : InteractionSpec
    similarity : float
        Cosine similarity of the text to the nearest phrasing, in [-1, 1].
    tempo : float
        Speed factor (> 1 faster, shorter clip).
    intensity : float
        Amplitude factor of the gestures.
    """

    spec: InteractionSpec
    similarity: float
    tempo: float
    intensity: float


def keeps_own_head(order) -> bool:
    """Return whether an interact order's character keeps its clip's head pose (the receiver of a hit), not the gaze."""
    spec = BY_NAME.get(order.action) if order.kind == "interact" else None
    return bool(spec is not None and spec.receiver_head and order.role == "receiver")


def style_from_text(text: str) -> tuple[float, float]:
    """Return (tempo, intensity) from adverbs and adjectives in ``text``; (1, 1) when it says none."""
    words = text.lower().split()
    tempo = 1.0 + 0.3 * any(w.startswith(_FAST) for w in words) - 0.25 * any(w.startswith(_SLOW) for w in words)
    intensity = 1.0 + 0.3 * any(w.startswith(_STRONG) for w in words) - 0.35 * any(w.startswith(_SOFT) for w in words)
    return float(tempo), float(intensity)


def with_variant(spec: InteractionSpec, text: str | None) -> InteractionSpec:
    """Return ``spec`` with the variant the text's words pick ("on the cheek" -> a kiss's ``cheek``), else as is."""
    words = (text or "").lower().replace(".", " ").replace(",", " ").split()
    for variant, triggers in spec.variants:
        if any(word.startswith(trigger) for word in words for trigger in triggers):
            return replace(spec, variant=variant)
    return spec


def rank_interactions(text: str) -> list[tuple[InteractionSpec, float]]:
    """Return every library interaction with its best cosine similarity to ``text``, nearest first."""
    from pipeline.text.embed import embed

    phrasings = [p for spec in LIBRARY for p in spec.phrasings]
    owners = [spec.name for spec in LIBRARY for _ in spec.phrasings]
    cleaned = (text or "").strip().rstrip(".").lower()
    similarities = embed(phrasings) @ embed([cleaned])[0]
    best = {}
    for name, score in zip(owners, similarities):
        best[name] = max(best.get(name, -1.0), float(score))
    return sorted(((BY_NAME[name], score) for name, score in best.items()), key=lambda pair: -pair[1])


def match_interaction(text: str, threshold: float = SIMILARITY_THRESHOLD, where: str | None = None) -> Match:
    """Return the library interaction nearest in meaning to ``text``.

    Parameters
    ----------
    text : str
        The order's interaction text ("the two people hug each other.").
    threshold : float
        Least similarity accepted.
    where : str, optional
        Names the order in the error.

    Raises
    ------
    MotionError
        When no phrasing reaches ``threshold``; the message lists the supported interactions.
    """
    spec, score = rank_interactions(text)[0]
    if score < threshold:
        raise MotionError(f"no known interaction matches {text!r} (nearest: {spec.name}, similarity "
                          f"{score:.2f} < {threshold}); supported: {', '.join(s.name for s in LIBRARY)}", where=where)
    tempo, intensity = style_from_text((text or "").strip().rstrip(".").lower())
    return Match(with_variant(spec, text), score, tempo, intensity)


def named_interaction(name: str, text: str | None, where: str | None = None) -> Match:
    """Return the library interaction called ``name`` (an order's ``action``), styled by ``text``; similarity 1."""
    if name not in BY_NAME:
        raise MotionError(f"the interaction library has no {name!r}; supported: "
                          f"{', '.join(s.name for s in LIBRARY)}", where=where)
    tempo, intensity = style_from_text((text or "").strip().rstrip(".").lower())
    return Match(with_variant(BY_NAME[name], text), 1.0, tempo, intensity)
