"""The ``act`` generator: every canonical action plays as its own clip on a real body.

Physical checks as the metrics compute them: FS (m²/frame²) and FP (m) on the foot markers,
no body part under the floor; then per action that the right joints move (nod pitches the
head, clap brings the palms together, kneel puts a knee on the floor, jump lifts both feet).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.metrics.physical import foot_penetration, foot_sliding, foot_thresholds
from pipeline.motion.act import ACT_ACTIONS, ACTIONS, FLOOR_PALM_M, WALKS, closest_actions
from pipeline.motion.generators import held_rise, Task, get_generator, standing_state
from pipeline.motion.interaction import palm_points
from pipeline.motion.seat import SIT_DOWN_S
from pipeline.plot.orders import Order

FS_MAX, FP_MAX = 1e-4, 0.005
#: Lowest any proxy vertex may go (fingertips touching the floor, a knee on it), metres.
FLOOR_MIN_M = -0.005
START_XY, START_YAW = np.array([0.6, -0.9]), 0.4
#: The living-room object an action aims at in these tests.
TARGETS = {"look": "TV", "point": "TV", "storm_off": "Bookshelf", "collapse": "Sofa"}


def play(body, grid, action, start=None, target=None, seed=1):
    """Return the act clip of ``action`` from ``start`` (default standing at START_XY), aiming at ``target``."""
    start = start or standing_state(body, START_XY, START_YAW)
    task = Task(Order("act", None if target is None else target.label, action=action), 0, "Jack", target, 30.0)
    return get_generator("act")(task, start, grid, body, np.random.default_rng(seed))


def posed(body, motion):
    world = forward_kinematics(body, motion.joint_rotations, motion.root_translation)
    return world, skin(body, world, "markers"), skin(body, world, "proxy")


def joint(body, world, name):
    return world[:, body.joint_index(name), :3, 3]


def seated_on_sofa(body, grid):
    task = Task(Order("sit", "sofa"), 0, "Jack", grid.object("Sofa"), 30.0, first=True)
    return get_generator("seat")(task, standing_state(body, START_XY, START_YAW), grid, body,
                                 np.random.default_rng(2)).end_state


@pytest.fixture(scope="module")
def living(grids):
    return grids("living_room")


@pytest.fixture(scope="module")
def clips(body, living):
    """Every action's clip, once."""
    return {name: play(body, living, name, target=living.object(TARGETS[name]) if name in TARGETS else None)
            for name in ACT_ACTIONS}


def test_vocabulary_is_the_contract():
    contract = ("look look_around look_window point nod shake_head shrug clap cheer cross_arms kneel crouch pick_up "
                "put_down jump stretch phone drink read write type tiptoe pace collapse storm_off wave bow").split()
    assert sorted(ACT_ACTIONS) == sorted(contract)
    assert all(isinstance(text, str) and text for text in ACT_ACTIONS.values())


@pytest.mark.parametrize("action", sorted(ACT_ACTIONS))
def test_every_action_is_its_own_clip_physically_sound(action, clips, body):
    motion = clips[action]
    assert [s.generator for s in motion.segments] == ["act"] and motion.checks[-1]["action"] == action
    world, markers, proxy = posed(body, motion)
    thresholds = foot_thresholds(body)
    assert foot_sliding(markers, thresholds) <= FS_MAX
    assert foot_penetration(markers, thresholds) <= FP_MAX
    assert proxy[..., 2].min() >= FLOOR_MIN_M
    # Something besides breathing moves (markers relative to the hips): not a relabelled idle.
    local = markers - world[:, :1, :3, 3]
    assert np.linalg.norm(local - local[:1], axis=-1).max() > 0.06
    assert np.linalg.norm(np.diff(motion.root_translation, axis=0), axis=1).max() < 0.08


@pytest.mark.parametrize("action", sorted(set(ACTIONS) - {"kneel", "jump", "stretch", "look_window"}))
def test_in_place_actions_keep_the_feet_still(action, clips, body):
    _, markers, _ = posed(body, clips[action])
    feet = markers[:, list(FOOT_MARKER_INDICES)]
    assert np.abs(feet - feet[:1]).max() < 1e-4


def test_unknown_action_names_the_closest(body, living):
    with pytest.raises(MotionError) as error:
        play(body, living, "clapp")
    assert "'clapp'" in str(error.value) and "clap" in str(error.value) and "Jack order 0" in str(error.value)
    assert closest_actions("shake head")[0][0] == "shake_head"
    assert closest_actions("kneels down and proposes")[0][0] == "kneel"
    assert closest_actions("talks on the phone")[0][0] == "phone"
    names = [name for name, _ in closest_actions("juggle")]
    assert len(names) == 3 and all(0 <= score <= 1 for _, score in closest_actions("juggle"))


def test_nod_pitches_the_head(clips, body):
    world, _, _ = posed(body, clips["nod"])
    head = world[:, body.joint_index("Head"), :3, :3]
    up = np.einsum("tij,j->ti", head @ np.linalg.inv(head[0]), np.array([0.0, 0.0, 1.0]))
    assert np.degrees(np.arccos(np.clip(up[:, 2], -1, 1))).max() > 15


def test_shake_head_turns_it_both_ways(clips, body):
    world, markers, _ = posed(body, clips["shake_head"])
    names = body.marker_names
    across = markers[:, names.index("LFHD")] - markers[:, names.index("RFHD")]
    angle = np.unwrap(np.arctan2(across[:, 1], across[:, 0]))
    assert (angle - angle[0]).max() > 0.3 and (angle - angle[0]).min() < -0.3


def test_clap_brings_the_palms_together(clips, body):
    world, _, _ = posed(body, clips["clap"])
    gap = np.linalg.norm(palm_points(body, world, "Left") - palm_points(body, world, "Right"), axis=1)
    assert gap.min() < 0.05 and gap[len(gap) // 2:].max() > 0.15
    assert (np.diff(np.sign(np.diff(gap))) > 0).sum() >= 4  # several claps, not one


def test_point_extends_the_arm_at_the_target(clips, body, living):
    motion = clips["point"]
    world, _, _ = posed(body, motion)
    key = motion.checks[-1]["frame"]
    reach = {side: np.linalg.norm(palm_points(body, world, side)[key] - joint(body, world, f"{side}Arm")[key])
             for side in ("Left", "Right")}
    side = max(reach, key=reach.get)
    shoulder, elbow, hand = (joint(body, world, f"{side}{n}")[key] for n in ("Arm", "ForeArm", "Hand"))
    cosine = np.dot(shoulder - elbow, hand - elbow) / np.linalg.norm(shoulder - elbow) / np.linalg.norm(hand - elbow)
    assert np.degrees(np.arccos(cosine)) > 150
    aim = living.object("TV").bounds.mean(axis=0)
    direction = (hand - shoulder) / np.linalg.norm(hand - shoulder)
    assert np.dot(direction, (aim - shoulder) / np.linalg.norm(aim - shoulder)) > 0.95


def test_look_turns_head_towards_the_target(clips, body, living):
    motion = clips["look"]
    _, markers, _ = posed(body, motion)
    names = body.marker_names
    key = motion.checks[-1]["frame"]
    face = 0.5 * (markers[key, names.index("LFHD")] + markers[key, names.index("RFHD")]) - \
        0.5 * (markers[key, names.index("LBHD")] + markers[key, names.index("RBHD")])
    aim = living.object("TV").bounds.mean(axis=0)[:2] - markers[key, names.index("LFHD"), :2]
    assert np.dot(face[:2], aim) / np.linalg.norm(face[:2]) / np.linalg.norm(aim) > 0.9


def test_shrug_raises_the_shoulders(clips, body):
    motion = clips["shrug"]
    world, _, _ = posed(body, motion)
    rise = joint(body, world, "LeftArm")[:, 2] - joint(body, world, "Spine2")[:, 2]
    assert rise.max() - rise[0] > 0.03


def test_cheer_raises_both_hands_over_the_head(clips, body):
    world, _, _ = posed(body, clips["cheer"])
    head = joint(body, world, "Head")[:, 2]
    assert all((palm_points(body, world, side)[:, 2] - head).max() > 0.3 for side in ("Left", "Right"))


def test_phone_at_the_ear_and_drink_at_the_mouth(clips, body):
    for action, markers_of, limit in (("phone", ("RFHD", "RBHD"), 0.16), ("drink", ("LCHEECK", "RCHEECK"), 0.13)):
        motion = clips[action]
        world, markers, _ = posed(body, motion)
        key = motion.checks[-1]["frame"]
        point = np.mean([markers[key, body.marker_names.index(m)] for m in markers_of], axis=0)
        assert np.linalg.norm(palm_points(body, world, "Right")[key] - point) < limit, action


def test_kneel_puts_a_knee_on_the_floor(clips, body):
    motion = clips["kneel"]
    world, _, proxy = posed(body, motion)
    key = motion.checks[-1]["frame"]
    knees = [np.where(np.linalg.norm(proxy[key] - joint(body, world, f"{s}Leg")[key], axis=1) < 0.12,
                      proxy[key, :, 2], np.inf).min() for s in ("Left", "Right")]
    assert min(knees) <= 0.05 and max(knees) > 0.3  # one knee down, the other up
    assert motion.root_translation[key, 2] < 0.6
    # It ends down on the knee and holds it; getting up (the way down backwards) ends on the start's feet.
    assert key == motion.frames - 1 and motion.end_state.seated.kind == "kneel"
    up = held_rise(body, motion.end_state, 30.0)
    assert up.root_translation[-1, 2] > 0.9 and up.end_state.seated is None
    assert np.allclose(up.end_state.feet, standing_state(body, START_XY, START_YAW).feet, atol=1e-6)


def test_crouch_pick_up_put_down_go_low(clips, body):
    for action in ("crouch", "pick_up", "put_down"):
        motion = clips[action]
        assert motion.root_translation[:, 2].min() < 0.6, action
    for action in ("pick_up", "put_down"):
        assert clips[action].root_translation[-1, 2] > 0.95, action  # back up
    # A crouch holds (the next order that needs standing gets up first).
    crouch = clips["crouch"]
    assert crouch.root_translation[-1, 2] < 0.6 and crouch.end_state.seated.kind == "crouch"
    assert held_rise(body, crouch.end_state, 30.0).root_translation[-1, 2] > 0.95
    for action in ("pick_up", "put_down"):
        world, _, _ = posed(body, clips[action])
        assert palm_points(body, world, "Right")[:, 2].min() < FLOOR_PALM_M + 0.01, action


def test_jump_lifts_both_feet_and_lands_where_it_took_off(clips, body):
    motion = clips["jump"]
    _, markers, _ = posed(body, motion)
    thresholds = foot_thresholds(body)
    feet = markers[:, list(FOOT_MARKER_INDICES), 2] - thresholds
    assert feet.min(axis=1).max() > 0.1  # at the top every foot marker is 10 cm up
    assert np.abs(markers[-1, list(FOOT_MARKER_INDICES)] - markers[0, list(FOOT_MARKER_INDICES)]).max() < 1e-4


def test_walking_actions(clips, body, living):
    storm = clips["storm_off"]
    speed = np.linalg.norm(np.diff(storm.root_translation[:, :2], axis=0), axis=1) * 30.0
    assert speed.max() > 1.4
    pace = clips["pace"].root_translation[:, :2]
    out = np.linalg.norm(pace - pace[0], axis=1)
    assert out.max() > 1.0 and out[-1] < 0.1 and (np.diff(np.sign(np.diff(out))) != 0).sum() >= 3
    tiptoe = clips["tiptoe"]
    _, markers, _ = posed(body, tiptoe)
    heels = markers[:, [body.marker_names.index("LHEE"), body.marker_names.index("RHEE")], 2]
    moving = np.linalg.norm(np.diff(tiptoe.root_translation[:, :2], axis=0), axis=1) > 0.003
    # On the toes (both heels up) while creeping; a turn on the spot towards the target may come first.
    up = (heels[1:][moving] - heels[0] > 0.02).all(axis=1)
    assert up.mean() > 0.8
    assert np.linalg.norm(tiptoe.root_translation[-1, :2] - tiptoe.root_translation[0, :2]) > 0.8


def test_collapse_drops_onto_the_seat_faster_than_sitting(clips, body):
    motion = clips["collapse"]
    assert motion.end_state.seated is not None and motion.end_state.seated.prim_path.endswith("Sofa")
    assert any(c["kind"] == "seat" for c in motion.checks)
    z = motion.root_translation[:, 2]
    # From the last frame standing tall to the first on the seat.
    landed = np.flatnonzero(z < z[-1] + 0.01)[0]
    began = np.flatnonzero(z[:landed] > z[-1] + 0.38)[-1]
    assert (landed - began) / 30.0 < 0.6 * SIT_DOWN_S


@pytest.mark.parametrize("action", ["read", "phone", "drink", "nod", "type"])
def test_seated_variants_move_only_the_upper_body(action, body, living):
    seated = seated_on_sofa(body, living)
    motion = play(body, living, action, start=seated)
    world, markers, _ = posed(body, motion)
    feet = markers[:, list(FOOT_MARKER_INDICES)]
    assert np.abs(feet - feet[:1]).max() < 1e-5 and np.allclose(motion.root_translation, seated.root)
    assert motion.end_state.seated is seated.seated
    local = markers - world[:, :1, :3, 3]
    assert np.linalg.norm(local - local[:1], axis=-1).max() > 0.05


def _facings_deg(body, motion, aim_xy, frame):
    """Return how far (deg) the face (front minus back head markers) and the chest (square to the shoulders) are
    from the direction to ``aim_xy`` (2,) at ``frame``, and how far the hips are."""
    world, markers, _ = posed(body, motion)
    names = body.marker_names

    def head(prefix):
        return 0.5 * (markers[frame, names.index(f"L{prefix}HD")] + markers[frame, names.index(f"R{prefix}HD")])[:2]

    def square(part):
        across = joint(body, world, f"Left{part}")[frame] - joint(body, world, f"Right{part}")[frame]
        return np.array([across[1], -across[0]])

    toward = aim_xy - joint(body, world, "Hips")[frame, :2]
    return [float(np.degrees(np.arccos(np.dot(v, toward) / np.linalg.norm(v) / np.linalg.norm(toward))))
            for v in (head("F") - head("B"), square("Arm"), square("UpLeg"))]


@pytest.mark.parametrize("action, target", [("nod", "Door"), ("nod", "Bookshelf"), ("point", "Bookshelf"),
                                            ("shrug", "Door")])
def test_seated_acts_at_something_turn_chest_and_face_to_it(action, target, body, living):
    """'Tom nods at him from the sofa' (stage probe s108: a seated nod kept the head on the seat's facing,
    35 deg off Sam; s104's seated point at the window turned the shoulders 10 deg of 63): seated, nobody turns on
    the feet, so the chest turns half the way (at most ~34 deg) and the face the rest; the hips stay on the seat.
    The bookshelf lies 77 deg to the side of the sofa's facing, the door 46 deg."""
    seated = seated_on_sofa(body, living)
    motion = play(body, living, action, start=seated, target=living.object(target))
    aim = living.object(target).bounds.mean(axis=0)[:2]
    face, chest, hips = _facings_deg(body, motion, aim, motion.frames // 2)
    assert hips > 40 and np.allclose(motion.root_translation, seated.root)
    assert face <= 15 and chest <= 0.6 * hips, (face, chest, hips)


def test_standing_only_actions_refuse_a_seated_start(body, living):
    with pytest.raises(MotionError, match="add a stand order first"):
        play(body, living, "jump", start=seated_on_sofa(body, living))


def test_type_at_a_desk_steps_up_and_puts_the_hands_on_it(body, grids):
    bedroom = grids("bedroom")
    desk = bedroom.object("Desk")
    start = standing_state(body, bedroom.walkable.nearest_walkable(np.zeros((1, 2)))[0], 0.0)
    motion = play(body, bedroom, "type", start=start, target=desk)
    world, markers, _ = posed(body, motion)
    key = motion.checks[-1]["frame"]
    top = desk.bounds[1, 2]
    for side in ("Left", "Right"):
        assert 0.0 < palm_points(body, world, side)[key, 2] - top < 0.07
    gap = np.maximum(0, np.maximum(desk.bounds[0, :2] - motion.root_translation[key, :2],
                                   motion.root_translation[key, :2] - desk.bounds[1, :2]))
    assert np.linalg.norm(gap) < 0.45
    assert foot_sliding(markers, foot_thresholds(body)) <= FS_MAX


def test_pick_up_from_a_bookshelf_reaches_into_a_shelf(body, living):
    """'Picks a book from the bookshelf' (top 1.47 m): steps up to it and the right palm goes into it at
    chest height, not down to the floor in front of it (it went to 0.17 m, 0.5 m off the shelf)."""
    shelf = living.object("Bookshelf")
    motion = play(body, living, "pick_up", target=shelf)
    world, markers, _ = posed(body, motion)
    palm = palm_points(body, world, "Right")
    key = motion.checks[-1]["frame"]
    gap = np.linalg.norm(np.maximum(0, np.maximum(shelf.bounds[0, :2] - palm[key, :2], palm[key, :2] - shelf.bounds[1, :2])))
    assert gap < 0.05 and 0.9 < palm[key, 2] < shelf.bounds[1, 2]
    assert palm[:, 2].min() > 0.6
    assert foot_sliding(markers, foot_thresholds(body)) <= FS_MAX
