"""Stage fidelity questions on hand-made joint tracks: the right motion passes, the reverse fails.

No build: a ComposedShot is assembled from straight-line joint tracks (two joints per hip so the
pelvis is their midpoint), a door and a window box, and orders rows with frames.
"""

import numpy as np
from pxr import Usd

from pipeline.metrics import fidelity
from pipeline.scene.grid import ObjectInfo

JOINTS = ("Hips", "LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "Spine2", "Neck", "Head", "LeftArm", "RightArm", "LeftHand", "RightHand")
FRAMES = 60


class Body:
    """What the questions ask of a body: where a joint is in the joint list, and its height."""

    height_m = 1.75

    def joint_index(self, name):
        return JOINTS.index(name)


def track(start_xy, end_xy, hand_reach=None):
    """Return (T, J, 4, 4) world transforms of a body walking start -> end, arms at its sides;
    ``hand_reach`` (3,) puts its right hand there in the last 10 frames."""
    world = np.tile(np.eye(4), (FRAMES, len(JOINTS), 1, 1))
    xy = np.linspace(start_xy, end_xy, FRAMES)
    heights = {"Hips": 1.0, "LeftUpLeg": 0.95, "RightUpLeg": 0.95, "LeftLeg": 0.5, "RightLeg": 0.5, "Spine2": 1.3, "Neck": 1.5, "Head": 1.6,
               "LeftArm": 1.42, "RightArm": 1.42, "LeftHand": 0.8, "RightHand": 0.8}
    for j, name in enumerate(JOINTS):
        world[:, j, :2, 3] = xy
        world[:, j, 2, 3] = heights[name]
    if hand_reach is not None:
        world[-10:, JOINTS.index("RightHand"), :3, 3] = hand_reach
    return world


def shot(world, orders):
    stage = Usd.Stage.CreateInMemory()
    stage.SetTimeCodesPerSecond(30)
    objects = [ObjectInfo("Door", "door", "/Shot/Scene/Door", np.array([[2.9, -2.0, 0.0], [3.0, -1.1, 2.0]])),
               ObjectInfo("Window", "window", "/Shot/Scene/Window", np.array([[-3.0, 0.0, 0.9], [-2.9, 1.2, 2.1]])),
               ObjectInfo("Sofa", "sofa", "/Shot/Scene/Sofa", np.array([[-1.0, 2.0, 0.0], [1.0, 3.0, 0.9]]))]
    return fidelity.ComposedShot(stage, {"characters": orders}, objects, {name: Body() for name in world}, world,
                                 {name: np.arange(FRAMES, dtype=float) for name in world})


def interact(partner):
    return {"kind": "interact", "partner": partner, "target": None, "startFrame": 40, "endFrame": FRAMES - 1}


def slap_shot(slapper):
    """Jack at x=0, Amy at x=0.8 facing each other; ``slapper``'s right hand reaches the other's head."""
    jack_head, amy_head = np.array([0.0, 0.0, 1.6]), np.array([0.8, 0.0, 1.6])
    world = {"Jack": track((0.0, 0.0), (0.0, 0.0), amy_head + [-0.1, 0, 0] if slapper == "Jack" else None),
             "Amy": track((0.8, 0.0), (0.8, 0.0), jack_head + [0.1, 0, 0] if slapper == "Amy" else None)}
    return shot(world, {"Jack": [{"kind": "start"}, interact("Amy")], "Amy": [{"kind": "start"}, interact("Jack")]})


def test_slap_by_the_actor_passes_and_the_reverse_fails():
    assert fidelity.reaches(slap_shot("Jack"), "Jack", "Amy", 1, "slap").passed
    reverse = fidelity.reaches(slap_shot("Amy"), "Jack", "Amy", 1, "slap")
    assert not reverse.passed and "the reverse 0.10 m" in reverse.detail


def test_entrance_starts_by_the_door():
    walks_in = shot({"Amy": track((2.4, -1.5), (0.0, 1.5))}, {"Amy": []})
    walks_to_door = shot({"Amy": track((0.0, 1.5), (2.4, -1.5))}, {"Amy": []})
    assert fidelity.starts_at(walks_in, "Amy", "door").passed
    assert not fidelity.starts_at(walks_to_door, "Amy", "door").passed
    assert fidelity.ends_at(walks_to_door, "Amy", "door").passed
    assert fidelity.visits_in_order(walks_in, "Amy", ["door", "window"]).passed is False
    assert fidelity.visits_in_order(walks_to_door, "Amy", ["door"]).passed


def test_stays_by_the_window_every_frame():
    stays = shot({"Jack": track((-2.5, 0.6), (-2.2, 0.4))}, {"Jack": []})
    wanders = shot({"Jack": track((-2.5, 0.6), (0.0, 0.0))}, {"Jack": []})
    assert fidelity.stays_at(stays, "Jack", "window").passed
    finding = fidelity.stays_at(wanders, "Jack", "window")
    assert not finding.passed and finding.measured > 1.2


def test_detour_counts_the_walk_beyond_the_straight_line():
    world = track((0.0, 0.0), (3.0, 0.0))
    straight = shot({"Jack": world}, {"Jack": []})
    assert fidelity.walk_detour(straight, "Jack", FRAMES - 1).measured < 0.05
    there_and_back = np.concatenate([track((0.0, 0.0), (3.0, 0.0))[::2], track((3.0, 0.0), (0.0, 0.5))[::2]])
    detour = shot({"Jack": there_and_back}, {"Jack": []})
    finding = fidelity.walk_detour(detour, "Jack", FRAMES - 1)
    assert not finding.passed and finding.measured > 2.0


def test_reply_must_start_after_the_act_it_answers():
    orders = {"Amy": [{"kind": "interact", "startFrame": 10, "endFrame": 30}],
              "Jack": [{"kind": "interact", "startFrame": 31, "endFrame": 50},
                       {"kind": "interact", "startFrame": 20, "endFrame": 40}]}
    composed = shot({"Amy": track((0, 0), (0, 0)), "Jack": track((1, 0), (1, 0))}, orders)
    assert fidelity.starts_after(composed, "Jack", 0, "Amy", 0).passed
    assert not fidelity.starts_after(composed, "Jack", 1, "Amy", 0).passed


def kiss_shot(kisser):
    """Jack at x=0, Amy at x=0.6; ``kisser`` leans in so the heads meet 0.1 m apart, the other stays upright."""
    world = {"Jack": track((0.0, 0.0), (0.0, 0.0)), "Amy": track((0.6, 0.0), (0.6, 0.0))}
    lean = np.linspace(0.0, 0.5, 20)[:, None] * (1 if kisser == "Jack" else -1)
    head = JOINTS.index("Head")
    world[kisser][40:, head, 0, 3] += lean[:, 0]
    return shot(world, {"Jack": [{"kind": "start"}, interact("Amy")], "Amy": [{"kind": "start"}, interact("Jack")]})


def test_kiss_direction_is_who_leans_in():
    """Head to head is the same distance both ways; the one whose head closes it kisses."""
    assert fidelity.reaches(kiss_shot("Jack"), "Jack", "Amy", 1, "kiss").passed
    swapped = fidelity.reaches(kiss_shot("Amy"), "Jack", "Amy", 1, "kiss")
    assert not swapped.passed and "Jack's Head moves 0.00 m" in swapped.detail
    assert fidelity.reaches(kiss_shot("Amy"), "Amy", "Jack", 1, "kiss").passed


def posed(xy, drop_m=0.0, lying=False):
    """Return a still body at ``xy``: standing, lowered by ``drop_m`` (seated), or lying along x."""
    world = track(xy, xy)
    world[:, :, 2, 3] -= drop_m
    if lying:
        head = JOINTS.index("Head")
        world[:, head, 0, 3] += 0.7
        world[:, head, 2, 3] = world[:, JOINTS.index("Hips"), 2, 3]
    return world


def test_sits_on_the_sofa_not_beside_it_nor_standing():
    seated = shot({"Amy": posed((0.0, 2.5), drop_m=0.45)}, {"Amy": []})
    assert fidelity.in_pose(seated, "Amy", 0, "sit", "sofa").passed
    assert not fidelity.in_pose(seated, "Amy", 0, "stand").passed
    squats_in_front = shot({"Amy": posed((0.0, 1.5), drop_m=0.45)}, {"Amy": []})
    assert not fidelity.in_pose(squats_in_front, "Amy", 0, "sit", "sofa").passed
    stands_on_it = shot({"Amy": posed((0.0, 2.5))}, {"Amy": []})
    finding = fidelity.in_pose(stands_on_it, "Amy", 0, "sit", "sofa")
    assert not finding.passed and finding.measured == "stand"
    lying = shot({"Amy": posed((0.0, 2.5), drop_m=0.4, lying=True)}, {"Amy": []})
    assert fidelity.in_pose(lying, "Amy", 0, "lie", "sofa").passed
    assert not fidelity.in_pose(lying, "Amy", 0, "sit", "sofa").passed


def test_sitting_on_a_high_seat_is_sitting():
    """A 0.65 m bed keeps the pelvis 0.8 m up (0.46 of the height): the level thighs say sitting."""
    perched = posed((0.0, 2.5), drop_m=0.15)
    assert fidelity.posture_at(shot({"Amy": perched}, {"Amy": []}), "Amy", 0)[0] == "stand"  # thighs hang
    for side in ("LeftLeg", "RightLeg"):
        perched[:, JOINTS.index(side), 1, 3] -= 0.45
        perched[:, JOINTS.index(side), 2, 3] = 0.75
    assert fidelity.in_pose(shot({"Amy": perched}, {"Amy": []}), "Amy", 0, "sit", "sofa").passed


def walk_order(start=0, end=FRAMES - 1):
    return {"kind": "walk", "target": "window", "startFrame": start, "endFrame": end}


def test_pace_words_are_measured_against_the_ordinary_walk():
    """60 frames at 30 fps: 3.2 m is 1.6 m/s (a rush), 1.2 m is 0.6 m/s (a tiptoe), 2.3 m ordinary."""
    def walked(metres):
        return shot({"Tom": track((0.0, 0.0), (-metres, 0.0))}, {"Tom": [walk_order()]})

    for metres, pace in ((3.2, "fast"), (1.2, "slow"), (2.3, "ordinary")):
        for word in ("fast", "slow", "ordinary"):
            assert fidelity.paced(walked(metres), "Tom", 0, word).passed is (word == pace), (metres, word)
    assert not fidelity.paced(walked(0.0), "Tom", 0, "slow").passed  # standing still is no walk


def test_a_walk_ends_by_its_place_and_a_stay_keeps_to_it():
    to_window = shot({"Tom": track((0.0, 0.0), (-2.6, 0.5))}, {"Tom": [walk_order(0, 59)]})
    assert fidelity.arrives_at(to_window, "Tom", 0, "window").passed
    assert not fidelity.arrives_at(to_window, "Tom", 0, "door").passed
    halfway = shot({"Tom": track((0.0, 0.0), (-2.6, 0.5))}, {"Tom": [walk_order(0, 20)]})
    assert not fidelity.arrives_at(halfway, "Tom", 0, "window").passed
    stay = {"kind": "stay", "startFrame": 50, "endFrame": FRAMES - 1}
    stays = shot({"Tom": track((0.0, 0.0), (-2.6, 0.5))}, {"Tom": [stay]})
    assert fidelity.stays_during(stays, "Tom", 0, "window").passed
    assert not fidelity.stays_during(shot({"Tom": track((-2.6, 0.5), (0.0, 0.0))}, {"Tom": [stay]}),
                                     "Tom", 0, "window").passed


def wave_shot(waver):
    """Zoe at x=0, Ben at x=2; ``waver`` (or nobody) raises a hand over the head from frame 40."""
    world = {"Zoe": track((0.0, 0.0), (0.0, 0.0)), "Ben": track((2.0, 0.0), (2.0, 0.0))}
    if waver:
        world[waver][40:, JOINTS.index("RightHand"), 2, 3] = 1.55
    return shot(world, {"Zoe": [{"kind": "start"}, interact("Ben")], "Ben": [{"kind": "start"}, interact("Zoe")]})


def test_wave_is_made_by_the_actor():
    assert fidelity.gestures(wave_shot("Zoe"), "Zoe", "Ben", 1, "wave").passed
    assert not fidelity.gestures(wave_shot("Ben"), "Zoe", "Ben", 1, "wave").passed
    assert not fidelity.gestures(wave_shot(None), "Zoe", "Ben", 1, "wave").passed
    assert not fidelity.gestures(wave_shot("Zoe"), "Zoe", "Ben", 1, "juggle").passed


def test_helped_up_is_the_receiver_rising():
    world = {"David": track((0.0, 0.0), (0.0, 0.0)), "Anna": posed((0.8, 0.0), drop_m=0.6)}
    world["Anna"][50:, :, 2, 3] += 0.6  # Anna is pulled to her feet
    helped = shot(world, {"David": [{"kind": "start"}, interact("Anna")],
                          "Anna": [{"kind": "start"}, interact("David")]})
    assert fidelity.gestures(helped, "David", "Anna", 1, "help_up").passed
    assert not fidelity.gestures(helped, "Anna", "David", 1, "help_up").passed


def test_a_pose_snapped_into_on_the_last_frame_is_not_held():
    snapped = posed((0.0, 1.4))
    snapped[-1] = posed((0.0, 2.5), drop_m=0.45)[-1]  # stands in front of the sofa, seated on the last frame
    composed = shot({"Amy": snapped}, {"Amy": []})
    assert fidelity.in_pose(composed, "Amy", FRAMES - 1, "sit", "sofa", hold_s=0.0).passed
    held = fidelity.in_pose(composed, "Amy", FRAMES - 1, "sit", "sofa", hold_s=-fidelity.POSE_HOLD_S)
    assert not held.passed and "frame 44" in held.detail
    jump = fidelity.largest_step(composed, "Amy")
    assert not jump.passed and jump.measured > 1.0
    assert fidelity.largest_step(shot({"Amy": track((0.0, 0.0), (3.0, 0.0))}, {"Amy": []}), "Amy").passed


def test_a_handshake_needs_the_hands_to_meet():
    def handshake(meet):
        world = {"Paul": track((0.0, 0.0), (0.0, 0.0)), "Kate": track((0.9, 0.0), (0.9, 0.0))}
        if meet:
            for name in world:
                world[name][40:, JOINTS.index("RightHand"), :3, 3] = (0.45, 0.0, 1.0)
        return shot(world, {"Paul": [{"kind": "start"}, interact("Kate")],
                            "Kate": [{"kind": "start"}, interact("Paul")]})

    assert fidelity.meets(handshake(True), "Paul", "Kate", 1, "handshake").passed
    apart = fidelity.meets(handshake(False), "Paul", "Kate", 1, "handshake")
    assert not apart.passed and apart.measured > 0.8
    assert not fidelity.meets(handshake(True), "Paul", "Kate", 1, "juggle").passed


def test_a_reply_is_made_after_the_act_it_answers():
    """Zoe waves (frames 40-49) and Ben waves back after it; his hand up while hers is fails."""
    def waves(ben_from):
        world = {"Zoe": track((0.0, 0.0), (0.0, 0.0)), "Ben": track((2.0, 0.0), (2.0, 0.0))}
        world["Zoe"][40:50, JOINTS.index("RightHand"), 2, 3] = 1.55
        world["Ben"][ben_from:, JOINTS.index("RightHand"), 2, 3] = 1.55
        first = {"kind": "interact", "partner": "Ben", "startFrame": 30, "endFrame": 49}
        back = {"kind": "interact", "partner": "Zoe", "startFrame": 30, "endFrame": FRAMES - 1}
        return shot(world, {"Zoe": [dict(first), dict(back, partner="Ben", startFrame=50)],
                            "Ben": [dict(first, partner="Zoe"), dict(back, startFrame=50)]})

    assert fidelity.answers_on_screen(waves(52), "Ben", 1, "wave", "Zoe", 0, "wave").passed
    overlapping = waves(42)  # the reply order's frames say 40 on: Ben's hand is up while Zoe's is
    overlapping.orders["characters"]["Ben"][1]["startFrame"] = 40
    overlapping.orders["characters"]["Zoe"][1]["startFrame"] = 40
    assert not fidelity.answers_on_screen(overlapping, "Ben", 1, "wave", "Zoe", 0, "wave").passed
    assert not fidelity.answers_on_screen(waves(52), "Ben", 1, "juggle", "Zoe", 0, "wave").passed


def test_a_clap_claps_and_a_put_down_reaches_its_surface():
    def act(action, target=None):
        return {"kind": "act", "action": action, "target": target, "startFrame": 0, "endFrame": FRAMES - 1}

    clapping = track((0.0, 0.0), (0.0, 0.0))
    clapping[:, JOINTS.index("LeftHand"), 1, 3] -= 0.2  # arms at the sides
    clapping[:, JOINTS.index("RightHand"), 1, 3] += 0.2
    for start in (10, 30):  # wrists meet twice in front of the chest
        clapping[start:start + 5, JOINTS.index("LeftHand"), :3, 3] = (0.3, 0.0, 1.2)
        clapping[start:start + 5, JOINTS.index("RightHand"), :3, 3] = (0.3, 0.05, 1.2)
    once = clapping.copy()
    once[30:35, JOINTS.index("LeftHand"), :3, 3] = (0.0, 0.2, 0.8)
    assert fidelity.acts_out(shot({"Leo": clapping}, {"Leo": [act("clap")]}), "Leo", 0, "clap").passed
    assert not fidelity.acts_out(shot({"Leo": once}, {"Leo": [act("clap")]}), "Leo", 0, "clap").passed
    still = clapping.copy()
    still[10:35] = clapping[0]
    assert not fidelity.acts_out(shot({"Leo": still}, {"Leo": [act("clap")]}), "Leo", 0, "clap").passed

    on_top, on_floor = track((0.0, 1.8), (0.0, 1.8)), track((0.0, 1.8), (0.0, 1.8))
    on_top[20:30, JOINTS.index("RightHand"), :3, 3] = (0.0, 2.1, 0.95)  # the sofa's top is 0.9 m
    on_floor[20:30, JOINTS.index("RightHand"), :3, 3] = (0.0, 1.9, 0.1)
    orders = {"Ida": [act("put_down", "sofa")]}
    assert fidelity.acts_out(shot({"Ida": on_top}, orders), "Ida", 0, "put_down").passed
    assert not fidelity.acts_out(shot({"Ida": on_floor}, orders), "Ida", 0, "put_down").passed
    assert fidelity.acts_out(shot({"Ida": on_floor}, {"Ida": [act("put_down")]}), "Ida", 0, "put_down").passed
    assert not fidelity.acts_out(shot({"Ida": on_floor}, orders), "Ida", 0, "nod").passed
    # A hand at the top's height beside the sofa, never over it, puts nothing on it.
    beside = track((0.0, 1.8), (0.0, 1.8))
    beside[20:30, JOINTS.index("RightHand"), :3, 3] = (0.0, 1.9, 0.9)
    assert not fidelity.acts_out(shot({"Ida": beside}, orders), "Ida", 0, "put_down").passed


def test_a_shrug_lifts_the_shoulders():
    def act(action):
        return {"kind": "act", "action": action, "target": None, "startFrame": 0, "endFrame": FRAMES - 1}

    still, shrug = track((0.0, 0.0), (0.0, 0.0)), track((0.0, 0.0), (0.0, 0.0))
    lift = 0.08 * np.sin(np.linspace(0.0, np.pi, FRAMES))
    for side in ("LeftArm", "RightArm"):
        shrug[:, JOINTS.index(side), 2, 3] += lift
    # Forearms out and open as in a shrug, shoulders down: not one.
    still[20:40, JOINTS.index("RightHand"), :3, 3] = (0.3, -0.3, 1.0)
    assert fidelity.acts_out(shot({"Max": shrug}, {"Max": [act("shrug")]}), "Max", 0, "shrug").passed
    assert not fidelity.acts_out(shot({"Max": still}, {"Max": [act("shrug")]}), "Max", 0, "shrug").passed


def test_detour_is_measured_from_where_the_way_to_the_seat_begins():
    """Out to x=3 and back to the start (a visit first), then 1 m straight on: only that last metre is the way."""
    there_and_back = np.concatenate([track((0.0, 0.0), (3.0, 0.0))[::2], track((3.0, 0.0), (0.0, 0.0))[::2]])
    there_and_back[45:] = track((0.0, 0.0), (1.0, 0.0))[:15]
    composed = shot({"Alma": there_and_back}, {"Alma": []})
    assert not fidelity.walk_detour(composed, "Alma", FRAMES - 1).passed
    assert fidelity.walk_detour(composed, "Alma", FRAMES - 1, from_frame=45).measured < 0.05


def test_a_while_pair_plays_at_the_same_time():
    orders = {"Tom": [{"kind": "act", "startFrame": 10, "endFrame": 50}],
              "Emma": [{"kind": "act", "startFrame": 12, "endFrame": 40},
                       {"kind": "act", "startFrame": 46, "endFrame": 59}]}
    composed = shot({"Tom": track((0, 0), (0, 0)), "Emma": track((1, 0), (1, 0))}, orders)
    assert fidelity.overlaps(composed, "Emma", 0, "Tom", 0).passed
    assert not fidelity.overlaps(composed, "Emma", 1, "Tom", 0).passed  # starts as Tom's is ending


def _hand_at_mouth(world, frames):
    """Put the right wrist 0.1 m in front of the head over ``frames`` (a slice): drinking, phoning."""
    head = world[frames, JOINTS.index("Head"), :3, 3]
    world[frames, JOINTS.index("RightHand"), :3, 3] = head + np.array([0.1, 0.0, 0.0])


def test_a_while_pair_is_seen_done_together_not_only_scheduled():
    """Orders 10-59 both: Emma drinks over 12-30; Tom phoning 15-40 is beside it, phoning 45-59 is not."""
    def phones(tom_frames):
        world = {"Tom": track((0, 0), (0, 0)), "Emma": track((2, 0), (2, 0))}
        _hand_at_mouth(world["Emma"], slice(12, 31))
        _hand_at_mouth(world["Tom"], tom_frames)
        orders = {"Tom": [{"kind": "act", "action": "phone", "startFrame": 10, "endFrame": 59}],
                  "Emma": [{"kind": "act", "action": "drink", "startFrame": 10, "endFrame": 59}]}
        return shot(world, orders)

    together, apart = phones(slice(15, 41)), phones(slice(45, 60))
    assert fidelity.overlaps(apart, "Tom", 0, "Emma", 0).passed  # the orders alone cannot tell
    assert fidelity.overlaps_on_screen(together, "Tom", 0, "phone", "Emma", 0, "drink").passed
    assert not fidelity.overlaps_on_screen(apart, "Tom", 0, "phone", "Emma", 0, "drink").passed
    assert not fidelity.overlaps_on_screen(together, "Tom", 0, "nod", "Emma", 0, "drink").passed  # no sign


def test_an_act_reply_is_made_after_what_it_answers():
    """Emma drinks (hand at the mouth 12-25); Tom answers with his own drink: from 30 passes, from 20 fails."""
    def answered(tom_from):
        world = {"Tom": track((0, 0), (0, 0)), "Emma": track((2, 0), (2, 0))}
        _hand_at_mouth(world["Emma"], slice(12, 26))
        _hand_at_mouth(world["Tom"], slice(tom_from, tom_from + 15))
        orders = {"Emma": [{"kind": "act", "action": "drink", "startFrame": 0, "endFrame": 27}],
                  "Tom": [{"kind": "act", "action": "drink", "startFrame": 28, "endFrame": 59}]}
        return shot(world, orders)

    assert fidelity.answers_on_screen(answered(30), "Tom", 0, "drink", "Emma", 0, "drink").passed
    early = answered(20)
    early.orders["characters"]["Tom"][0]["startFrame"] = 18
    assert not fidelity.answers_on_screen(early, "Tom", 0, "drink", "Emma", 0, "drink").passed


def turned(world, forward_xy):
    """Return ``world`` with its hip and shoulder joints 0.1 m either side of the pelvis line, the body
    facing ``forward_xy`` (2,) or (T, 2)."""
    world = world.copy()
    forward = np.broadcast_to(np.asarray(forward_xy, dtype=float), (FRAMES, 2))
    forward = forward / np.linalg.norm(forward, axis=1, keepdims=True)
    left = np.column_stack([-forward[:, 1], forward[:, 0]])  # up x forward: the body's left
    for side, sign in (("Left", 1.0), ("Right", -1.0)):
        for part in ("UpLeg", "Arm"):
            world[:, JOINTS.index(f"{side}{part}"), :2, 3] += sign * 0.1 * left
    return world


def test_a_walk_over_to_someone_is_the_walker_reaching_them():
    orders = {"Jack": [{"kind": "walk", "partner": "Amy"}], "Amy": [{"kind": "stay"}]}
    comes = shot({"Jack": track((3.0, 0.0), (1.0, 0.0)), "Amy": track((0.0, 0.0), (0.0, 0.0))}, orders)
    assert fidelity.reaches_person(comes, "Jack", "Amy").passed
    # She walks to him instead; he never gets near her; they start side by side (no walk to see).
    fetched = shot({"Jack": track((3.0, 0.0), (3.0, 0.0)), "Amy": track((0.0, 0.0), (2.0, 0.0))}, orders)
    assert not fidelity.reaches_person(fetched, "Jack", "Amy").passed
    short = shot({"Jack": track((3.0, 0.0), (2.0, 0.0)), "Amy": track((0.0, 0.0), (0.0, 0.0))}, orders)
    assert not fidelity.reaches_person(short, "Jack", "Amy").passed
    beside = shot({"Jack": track((1.0, 0.0), (1.0, 0.0)), "Amy": track((0.0, 0.0), (0.0, 0.0))}, orders)
    assert not fidelity.reaches_person(beside, "Jack", "Amy").passed
    # Both come in by one door: she walks off to the window first, then he walks over to her.
    amy, jack = track((0.0, 0.0), (-3.0, 0.0)), track((0.8, 0.0), (0.8, 0.0))
    amy[30:] = amy[29]
    jack[30:] = track((0.8, 0.0), (-2.0, 0.0))[:30]
    assert fidelity.reaches_person(shot({"Jack": jack, "Amy": amy}, orders), "Jack", "Amy").passed
    assert not fidelity.reaches_person(shot({"Jack": jack, "Amy": amy}, orders), "Amy", "Jack").passed


def test_what_the_other_walked_before_the_walker_set_off_is_not_coming_to_him():
    """Stage probe s91: 'Mara walks in and stops by the desk. Hugo gets up and hugs her.' She walked
    4.0 -> 2.3 m while he lay still; then he walked over to her. Counted from his last standstill, he
    reached her. Her walking up to him while he stands (before or after a walk of his own) is not."""
    orders = {"Hugo": [{"kind": "stand"}], "Mara": [{"kind": "walk"}]}
    mara, hugo = track((4.0, 0.0), (0.6, 0.0)), track((0.0, 0.0), (0.0, 0.0))
    mara[30:] = mara[29]  # at the desk (x 2.33) from frame 29 on
    hugo[30:] = track((0.0, 0.0), (2.4, 0.0))[:30]  # up to x 1.18
    assert fidelity.reaches_person(shot({"Hugo": hugo, "Mara": mara}, orders), "Hugo", "Mara").passed
    # He walks 1.4 m towards her and stops; a second later she walks up to him: she reached him.
    hugo, mara = track((0.0, 0.0), (9.0, 0.0)), track((4.0, 0.0), (4.0, 0.0))
    hugo[10:] = hugo[9]
    mara[30:] = track((4.0, 0.0), (0.0, 0.0))[:30]
    assert not fidelity.reaches_person(shot({"Hugo": hugo, "Mara": mara}, orders), "Hugo", "Mara").passed


def test_one_walking_past_first_does_not_hide_the_walk_over_that_follows():
    """Stage probe s116: 'Lisa is sitting at the table. Tom walks in and heads for the counter. Lisa gets
    up and walks over to him.' Tom's way in passed 0.6 m from her chair (the first frame within 1.5 m),
    then she walked up to him at the counter: that later approach is hers. Broken inputs still fail:
    she sits on while he walks past and then comes back to her; she never walks over."""
    orders = {"Lisa": [{"kind": "walk", "partner": "Tom"}], "Tom": [{"kind": "walk"}]}
    lisa, tom = track((0.0, 0.0), (0.0, 0.0)), track((3.0, -3.0), (3.0, 3.0))
    tom[:30] = track((3.0, -3.0), (0.6, 0.0))[::2]  # in, past her chair 0.6 m away (f29) ...
    tom[30:45] = track((0.6, 0.0), (3.0, 2.0))[::4]  # ... and on to the counter, 3.6 m from her
    tom[45:] = tom[44]
    lisa[45:] = track((0.0, 0.0), (2.3, 1.5))[::4]  # she gets up and walks up to him there
    assert fidelity.reaches_person(shot({"Lisa": lisa, "Tom": tom}, orders), "Lisa", "Tom").passed
    still = track((0.0, 0.0), (0.0, 0.0))
    back = tom.copy()
    back[45:] = track((3.0, 2.0), (0.6, 0.4))[::4]  # he comes back to her
    assert not fidelity.reaches_person(shot({"Lisa": still, "Tom": back}, orders), "Lisa", "Tom").passed
    assert not fidelity.reaches_person(shot({"Lisa": still, "Tom": tom}, orders), "Lisa", "Tom").passed


def test_a_walk_over_from_just_beyond_reach_counts_on_to_where_she_stops():
    """Stage probe s116 again: Lisa got up 1.89 m from Tom at the counter and walked up to him, 0.9 m; only
    0.39 m of it lay before the 1.5 m, and the approach was counted only that far. Now on to where they
    are nearest before she stops. Broken inputs still fail: she steps 0.3 m and stops, then he comes the
    rest of the way; she never walks; he walks to her."""
    orders = {"Lisa": [{"kind": "walk", "partner": "Tom"}], "Tom": [{"kind": "walk"}]}
    tom = track((1.89, 0.0), (1.89, 0.0))
    lisa = track((0.0, 0.0), (0.0, 0.0))
    lisa[20:40] = track((0.0, 0.0), (1.0, 0.0))[::3][:20]  # f20-39: 0.05 m a frame, 1.5 m/s
    lisa[40:] = lisa[39]
    assert fidelity.reaches_person(shot({"Lisa": lisa, "Tom": tom}, orders), "Lisa", "Tom").passed
    stepped, comes = lisa.copy(), tom.copy()
    stepped[20:26] = track((0.0, 0.0), (0.3, 0.0))[np.linspace(0, FRAMES - 1, 6).astype(int)]
    stepped[26:] = stepped[25]  # 0.3 m by f25, then still
    comes[40:] = track((1.89, 0.0), (0.8, 0.0))[::3][:20]
    assert not fidelity.reaches_person(shot({"Lisa": stepped, "Tom": comes}, orders), "Lisa", "Tom").passed
    still = track((0.0, 0.0), (0.0, 0.0))
    assert not fidelity.reaches_person(shot({"Lisa": still, "Tom": comes}, orders), "Lisa", "Tom").passed
    assert not fidelity.reaches_person(shot({"Lisa": still, "Tom": tom}, orders), "Lisa", "Tom").passed


def test_an_act_at_someone_or_something_faces_it():
    orders = {"Amy": [{"kind": "act", "action": "nod", "partner": "Jack", "startFrame": 0, "endFrame": FRAMES - 1}],
              "Jack": [{"kind": "stay"}]}
    jack = track((2.0, 0.0), (2.0, 0.0))
    facing = shot({"Amy": turned(track((0.0, 0.0), (0.0, 0.0)), (1.0, 0.1)), "Jack": jack}, orders)
    assert fidelity.faces_during(facing, "Amy", 0, "Jack").passed
    away = shot({"Amy": turned(track((0.0, 0.0), (0.0, 0.0)), (0.0, 1.0)), "Jack": jack}, orders)
    found = fidelity.faces_during(away, "Amy", 0, "Jack")
    assert not found.passed and found.measured > 80
    # A place: its nearest box point (the window box spans y 0-1.2 at x -3).
    assert fidelity.faces_during(away, "Amy", 0, "sofa").passed
    assert not fidelity.faces_during(away, "Amy", 0, "window").passed
    assert not fidelity.faces_during(away, "Amy", 0, "piano").passed


def seated_turning(hips_xy, chest_xy, face_xy, drop_m=0.45):
    """Return a body still at the origin, lowered by ``drop_m`` (seated), its hips facing ``hips_xy``,
    its shoulders ``chest_xy`` and its face (the Head joint's +Z axis, as in the rig) ``face_xy`` (each (2,))."""
    world = turned(posed((0.0, 0.0), drop_m=drop_m), hips_xy)
    arms = turned(posed((0.0, 0.0), drop_m=drop_m), chest_xy)
    for side in ("LeftArm", "RightArm"):
        world[:, JOINTS.index(side)] = arms[:, JOINTS.index(side)]
    face = np.array([*face_xy, 0.0]) / np.linalg.norm(face_xy)
    up = np.array([0.0, 0.0, 1.0])
    world[:, JOINTS.index("Head"), :3, :3] = np.column_stack([np.cross(up, face), up, face])
    return world


def test_one_seated_faces_an_aim_with_chest_and_face():
    """Seated, the hips face where the seat does ('nods at him from the sofa', stage probes s97/s104:
    the hips 47-63 deg off the window): the chest and the face turn to the aim, and that is facing it;
    turned away, or standing with the hips away, it is not (hips and shoulders as before)."""
    orders = {"Amy": [{"kind": "act", "action": "nod", "partner": "Jack", "startFrame": 0, "endFrame": FRAMES - 1}],
              "Jack": [{"kind": "stay"}]}
    jack = track((2.0, 0.0), (2.0, 0.0))
    seat_side = (0.0, 1.0)  # Jack is 90 deg to her side
    towards = shot({"Amy": seated_turning(seat_side, (0.64, 0.77), (1.0, 0.0)), "Jack": jack}, orders)
    assert fidelity.posture_at(towards, "Amy", 0)[0] == "sit"
    found = fidelity.faces_during(towards, "Amy", 0, "Jack")
    assert found.passed and found.measured < 30, found.detail
    away = shot({"Amy": seated_turning(seat_side, (-0.64, 0.77), (-1.0, 0.2)), "Jack": jack}, orders)
    assert not fidelity.faces_during(away, "Amy", 0, "Jack").passed
    ahead = shot({"Amy": seated_turning(seat_side, seat_side, seat_side), "Jack": jack}, orders)
    assert not fidelity.faces_during(ahead, "Amy", 0, "Jack").passed
    standing = shot({"Amy": seated_turning(seat_side, (0.64, 0.77), (1.0, 0.0), drop_m=0.0), "Jack": jack}, orders)
    assert not fidelity.faces_during(standing, "Amy", 0, "Jack").passed


def test_seen_at_the_first_frame():
    orders = {"Amy": [{"kind": "start", "target": "door"}]}
    seen = shot({"Amy": track((2.5, -1.5), (0.0, 0.0))}, orders)
    assert fidelity.seen_at_start(seen, "Amy").passed
    seen.stage.DefinePrim("/Shot/Cast/Amy", "Xform").GetAttribute("visibility")
    from pxr import UsdGeom
    UsdGeom.Imageable(seen.stage.GetPrimAtPath("/Shot/Cast/Amy")).CreateVisibilityAttr().Set("invisible", 0)
    assert not fidelity.seen_at_start(seen, "Amy").passed


def test_a_pick_up_from_a_bookshelf_reaches_into_a_shelf():
    """A bookshelf (top 1.5 m) is reached into at a shelf: not on its top, not down on the floor in front,
    nor with the hand hanging beside it."""
    act = {"kind": "act", "action": "pick_up", "target": "bookshelf", "startFrame": 0, "endFrame": FRAMES - 1}
    shelf = ObjectInfo("Bookshelf", "bookshelf", "/Shot/Scene/Bookshelf", np.array([[1.0, 1.0, 0.0], [2.0, 1.35, 1.5]]))
    reaches, floor, hangs = (track((1.5, 0.5), (1.5, 0.5)) for _ in range(3))
    reaches[20:30, JOINTS.index("RightHand"), :3, 3] = (1.45, 1.05, 1.15)
    floor[20:30, JOINTS.index("RightHand"), :3, 3] = (1.45, 0.8, 0.15)
    hangs[:, JOINTS.index("RightHand"), :3, 3] = (1.45, 0.95, 0.8)
    for world, passes in ((reaches, True), (floor, False), (hangs, False)):
        composed = shot({"Ida": world}, {"Ida": [act]})
        composed.objects.append(shelf)
        assert fidelity.acts_out(composed, "Ida", 0, "pick_up").passed is passes


def _walk_then_sit(down, sit_from=61, frames=300):
    """Amy walks 1.5 m in 2 s, stands, and sits at frame ``down`` (pelvis down, thighs level)."""
    world = np.tile(np.eye(4), (frames, len(JOINTS), 1, 1))
    xy = np.vstack([np.linspace((0.0, 0.0), (0.0, 1.5), 61), np.tile((0.0, 1.5), (frames - 61, 1))])
    standing = {"Hips": 1.0, "LeftUpLeg": 0.95, "RightUpLeg": 0.95, "LeftLeg": 0.5, "RightLeg": 0.5, "Spine2": 1.3,
                "Neck": 1.5, "Head": 1.6, "LeftArm": 1.42, "RightArm": 1.42, "LeftHand": 0.8, "RightHand": 0.8}
    for j, name in enumerate(JOINTS):
        world[:, j, :2, 3] = xy
        world[:, j, 2, 3] = standing[name]
        world[down:, j, 2, 3] = standing[name] - 0.5 + (0.45 if name in ("LeftLeg", "RightLeg") else 0.0)
        if name in ("LeftLeg", "RightLeg"):
            world[down:, j, 1, 3] -= 0.45  # the knees forward: thighs level
    orders = {"Amy": [{"kind": "walk", "startFrame": 0, "endFrame": 61},
                      {"kind": "sit", "startFrame": sit_from, "endFrame": frames}]}
    stage = Usd.Stage.CreateInMemory()
    stage.SetTimeCodesPerSecond(30)
    return fidelity.ComposedShot(stage, {"characters": orders}, [], {"Amy": Body()}, {"Amy": world},
                                 {"Amy": np.arange(frames, dtype=float)})


def test_a_sitter_sits_soon_after_stopping_by_the_seat():
    """From stopping to sitting: 0.6 s passes; standing there 6 s first (the demo's second walk and
    turn on the spot) fails; waiting for someone (the sit order starts late) is not counted."""
    assert fidelity.posture_at(_walk_then_sit(70), "Amy", 80)[0] == "sit"
    prompt = fidelity.sit_delay(_walk_then_sit(70), "Amy", 1, 0)
    assert prompt.passed and prompt.measured < 1.0
    late = fidelity.sit_delay(_walk_then_sit(240), "Amy", 1, 0)
    assert not late.passed and late.measured > 5.0
    assert fidelity.sit_delay(_walk_then_sit(240, sit_from=225), "Amy", 1, 0).passed


def test_sitting_up_where_she_lies_stays_down_and_getting_up_fails():
    """'Lena, lying on the bed, sits up': lying, then sitting, never standing; standing up between fails."""
    sits_up = posed((0.0, 2.5), drop_m=0.6, lying=True)
    sits_up[30:] = posed((0.0, 2.5), drop_m=0.45)[30:]
    assert fidelity.stays_down(shot({"Lena": sits_up}, {"Lena": []}), "Lena", FRAMES - 1).passed
    gets_up = sits_up.copy()
    gets_up[20:40] = posed((0.0, 1.5))[20:40]  # stands, walks round and sits down again
    finding = fidelity.stays_down(shot({"Lena": gets_up}, {"Lena": []}), "Lena", FRAMES - 1)
    assert not finding.passed and finding.measured == 20.0 and "stands at frame 20" in finding.detail
    assert fidelity.stays_down(shot({"Lena": gets_up}, {"Lena": []}), "Lena", 19).passed
