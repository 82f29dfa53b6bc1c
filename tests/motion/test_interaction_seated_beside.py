"""Issue 13: two people sitting side by side touch in their seats ("Amy sits next to Jack on the sofa and
kisses him on the cheek", "they hug on the sofa", "they hold hands", "he puts his arm around her").

``InteractionSpec.seated_beside`` interactions with both partners sitting side by side play through
``pipeline.motion.seated_beside``: both pelvises stay on the seat, the toucher's mouth or hands reach
their marks on the other, and both are still seated after it. Two sitters out of each other's reach
get up first (the actor; the kissed one stays seated). Before this change the pair raised "add a
stand order" (the parser stood both up, and the kiss was played standing beside the sofa).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.metrics.physical import human_penetration
from pipeline.motion.generators import Task, get_pair_generator, grid_path, initial_state
from pipeline.motion.interaction_library import BY_NAME, LIBRARY
from pipeline.motion.seat import seat_motion
from pipeline.motion.seated_beside import beside_touches, partner_side, sits_beside
from pipeline.motion.seated_pair import plays_seated
from pipeline.plot.orders import Order
from pipeline.scene.seat_sharing import split_part

#: The worst declared contact (mouth on the cheek, a hand on the shoulder or back, palms), metres: the
#: standing pairs' 2 cm gate plus what a sitter's held hips leave to a lean (measured 0.00-0.03).
CONTACT_M = 0.04
#: Human-human penetration while they touch (measured 0.005-0.07: arms round each other's backs).
HHP_MAX = 0.09


def _seated(grid, body, name, seat, part, count, seed):
    """Return ``name`` sitting on part ``part`` of ``count`` of ``seat`` from the first frame."""
    target = split_part(grid.object(seat), part, count, grid.sdf) if count > 1 else grid.object(seat)
    start = initial_state(body, grid, np.random.default_rng(seed), name)
    return seat_motion(body, grid, target, "sit", start, 30.0, np.random.default_rng(seed + 1), f"{name} sit",
                       walk_path=lambda a, b: grid_path(grid, a, b, name), seated_start=True)[-1][1].end_state


def _play(grid, bodies, states, action, text):
    tasks = (Task(Order("interact", None, text, "Jack", role="actor", action=action), 1, "Amy", None, 30.0),
             Task(Order("interact", None, text, "Amy", role="receiver", action=action), 0, "Jack", None, 30.0))
    return get_pair_generator("interaction")(tasks, states, (0, 0), grid, bodies, np.random.default_rng(2))


CASES = [("kiss", "one kisses the other on the cheek"), ("hug", "they hug"), ("hold_hands", "they hold hands"),
         ("side_hug", "one puts an arm around the other's shoulders")]


@pytest.mark.parametrize("action,text", CASES, ids=[case[0] for case in CASES])
@pytest.mark.parametrize("parts", [(0, 1), (1, 0)], ids=("she-on-his-right", "she-on-his-left"))
def test_two_on_the_sofa_touch_in_their_seats(grids, action, text, parts):
    grid = grids("living_room")
    bodies = build_body(1.0, 2), build_body(0.0, 1)
    states = (_seated(grid, bodies[0], "Amy", "Sofa", parts[0], 2, 7), _seated(grid, bodies[1], "Jack", "Sofa", parts[1], 2, 5))
    assert sits_beside(states) and plays_seated(BY_NAME[action], states)
    clips = _play(grid, bodies, states, action, text)
    inter = [parts_[-1] for parts_ in clips]
    check = inter[0].checks[0]
    assert check["interaction"] == action and check["seated"] and inter[1].checks[0]["seated"]
    for k in range(2):
        # Nobody walks or gets up: one clip each, the pelvis held on the seat, still seated after it.
        assert len(clips[k]) == 1
        assert np.abs(inter[k].root_translation - states[k].root).max() < 0.02
        assert inter[k].end_state.seated is states[k].seated
    assert check["contact_error_m"] <= CONTACT_M, check
    worlds = [forward_kinematics(b, m.joint_rotations, m.root_translation) for b, m in zip(bodies, inter)]
    joint = lambda k, name: worlds[k][:, bodies[k].joint_index(name), :3, 3]
    key = check["frame"]
    if action == "kiss":
        # The kisser's head goes to the other's (the fidelity check's reach), more than the other's comes to it.
        apart = np.linalg.norm(joint(0, "Head") - joint(1, "Head"), axis=1)
        assert apart[key] <= 0.3 < apart[0]
        moved = [float(np.linalg.norm(joint(k, "Head")[key, :2] - joint(k, "Head")[0, :2])) for k in range(2)]
        assert moved[0] > moved[1] + 0.02, moved
    else:
        # A hand of the toucher (each, in a hug or held hands) on or round the other's body.
        touchers = (0, 1) if action in ("hug", "hold_hands") else (0,)
        aims = {"hug": ("Spine1", "Spine2"), "hold_hands": ("LeftHand", "RightHand"),
                "side_hug": ("LeftShoulder", "RightShoulder")}[action]
        reach = {"hug": 0.35, "hold_hands": 0.15, "side_hug": 0.30}[action]
        for k in touchers:
            near = min(np.linalg.norm(joint(k, hand) - joint(1 - k, aim), axis=1).min()
                       for hand in ("LeftHand", "RightHand") for aim in aims)
            assert near <= reach, (k, near)
    proxies = [skin(b, w, "proxy") for b, w in zip(bodies, worlds)]
    assert human_penetration(proxies[0], bodies[0].proxy_faces, proxies[1], bodies[1].proxy_faces) <= HHP_MAX
    markers = [skin(b, w, "markers") for b, w in zip(bodies, worlds)]
    assert all(grid.sdf.inside(m.reshape(-1, 3)).reshape(m.shape[:2]).sum(axis=1).max() <= 2 for m in markers)


def test_contacts_are_mirrored_to_the_side_the_other_sits_on():
    kiss = BY_NAME["kiss"].__class__(**{**vars(BY_NAME["kiss"]), "variant": "cheek"})
    assert [t.target for t in beside_touches(kiss, "Left")] == ["RCHEECK", "RSHO"]  # her right cheek faces him
    assert [t.target for t in beside_touches(kiss, "Right")] == ["LCHEECK", "LSHO"]
    assert [(t.person, t.side, t.target) for t in beside_touches(BY_NAME["hug"], "Left")] == [
        (0, "Left", "LBSH"), (1, "Right", "RBAK")]  # each near arm round the other's far side
    assert beside_touches(BY_NAME["side_hug"], "Left")[0].target == BY_NAME["side_hug"].touches[0].target
    assert {spec.name for spec in LIBRARY if spec.seated_beside} == {"kiss", "hug", "hold_hands", "side_hug"}


def test_out_of_reach_the_actor_gets_up_and_the_kissed_one_stays_seated(grids):
    """Sofa and armchair: not side by side; a kiss is then given standing to her in her seat, a hug on the feet."""
    grid = grids("living_room")
    bodies = build_body(1.0, 2), build_body(0.0, 1)
    states = (_seated(grid, bodies[0], "Amy", "Sofa", 0, 1, 7), _seated(grid, bodies[1], "Jack", "Armchair", 0, 1, 5))
    assert not sits_beside(states) and not plays_seated(BY_NAME["hug"], states)
    kiss = _play(grid, bodies, states, "kiss", "one kisses the other on the cheek")
    assert kiss[0][0].segments[0].generator == "seat" and kiss[0][-1].end_state.seated is None
    assert kiss[1][-1].end_state.seated is states[1].seated and kiss[1][-1].checks[0]["seated"]
    hug = _play(grid, bodies, states, "hug", "they hug")
    assert all(parts_[0].segments[0].generator == "seat" and parts_[-1].end_state.seated is None for parts_ in hug)
    assert hug[0][-1].checks[0]["contact_error_m"] <= 0.02


def test_side_by_side_needs_both_sitting_close_and_facing_alike():
    from dataclasses import replace

    from pipeline.motion.types import Seated, State

    def sitting(xy, facing, kind="sit"):
        seat = Seated(kind, "/Sofa", np.zeros(2), np.asarray(facing, float), np.zeros((2, 3)), np.zeros((1, 1, 4)),
                      np.zeros((1, 3)))
        return State(np.zeros((1, 4)), np.array([*xy, 0.5]), np.asarray(facing, float), np.zeros((2, 3)), seat)
    her = sitting((0.0, 0.0), (0.0, -1.0))
    assert sits_beside((her, sitting((0.55, 0.0), (0.0, -1.0))))
    assert partner_side((her, sitting((0.55, 0.0), (0.0, -1.0)))) == "Left"  # facing -y, +x is her left
    assert partner_side((her, sitting((-0.55, 0.0), (0.0, -1.0)))) == "Right"
    assert not sits_beside((her, sitting((1.2, 0.0), (0.0, -1.0))))  # a long sofa's far end
    assert not sits_beside((her, her))  # one place, not two
    assert not sits_beside((her, sitting((0.5, 0.0), (0.0, 1.0))))  # facing each other across a table
    assert not sits_beside((her, sitting((0.1, -0.6), (0.0, -1.0))))  # in front of her, not beside
    assert not sits_beside((her, sitting((0.55, 0.0), (0.0, -1.0), "lie")))
    assert not sits_beside((her, replace(her, seated=None, root=np.array([0.55, 0.0, 0.9]))))
