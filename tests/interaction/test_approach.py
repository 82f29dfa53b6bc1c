"""Issue 7: where B walks before an interaction keeps the two bodies apart (and out of the walls).

The paper shot's A (Amy) waits at the living-room door facing it: no upstream draw 1.0-1.2 m
in front of her is walkable, and the old fallback (the walkable point nearest to 1.1 m in
front) lay right beside her, so Jack waited inside her. These tests put A there, in the
living room's scene grid as a shot's scene module bakes it (walls solid, unlike the cropped
``preset_grid`` of the motion tests).
"""
import numpy as np
import pytest
from pxr import Usd

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.cli import main
from pipeline.metrics.physical import human_penetration
from pipeline.motion.generators import (APPROACH_CLEARANCE_M, INTERACT_DISTANCE_M, Task, approach_partner,
                                        get_pair_generator, initial_state)
from pipeline.motion.pose import facing_of, yaw_of
from pipeline.plot.orders import Order
from pipeline.scene.load import load_scene_grid
from pipeline.scene.navmesh import find_path

from tests.conftest import QUICK_PLOT


@pytest.fixture(scope="module")
def bodies():
    return build_body(0.0, 1), build_body(1.0, 2)


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """The living room's SceneGrid, read back from a shot's built scene layer."""
    path = tmp_path_factory.mktemp("approach") / "shot.usda"
    assert main(["new", str(path), "--scene", "living_room", "--plot", QUICK_PLOT, "--cast", "Jack:male"]) == 0
    assert main(["build", str(path), "--only", "scene"]) == 0
    return load_scene_grid(Usd.Stage.Open(str(path)))


def at_the_door(grid):
    """Return (xy, body yaw) of someone standing at the living-room door, facing it."""
    door = grid.object("Door").bounds.mean(axis=0)[:2]
    xy = grid.walkable.nearest_walkable(door[None])[0]
    return xy, float(yaw_of(door - xy))


def proxy_at(body, state):
    world = forward_kinematics(body, np.asarray(state.rotations)[None], np.asarray(state.root)[None])
    return skin(body, world, "proxy")


def test_the_door_leaves_no_upstream_draw_free(grid):
    # The situation the fallback is for: the half-ring in front of A is (all but) off the floor.
    xy, yaw = at_the_door(grid)
    forward = facing_of(yaw)
    heading = np.arctan2(forward[1], forward[0])
    angles = heading + np.linspace(-np.pi / 2, np.pi / 2, 61)[1:-1]
    ring = [xy + r * np.column_stack([np.cos(angles), np.sin(angles)]) for r in np.linspace(*INTERACT_DISTANCE_M, 5)]
    assert grid.walkable.is_walkable(np.concatenate(ring)).mean() < 0.05


@pytest.mark.parametrize("turn_deg", [-20, 0, 20])
@pytest.mark.parametrize("seed", range(2))
def test_approach_goal_at_the_door_keeps_clear_of_a(seed, turn_deg, bodies, grid):
    rng = np.random.default_rng(seed)
    xy, yaw = at_the_door(grid)
    state_a = initial_state(bodies[0], grid, rng, "A", (xy, yaw + np.radians(turn_deg)))
    state_b = initial_state(bodies[1], grid, rng, "B")
    goal = approach_partner(grid, state_a, state_b, rng, "B", bodies)
    distance = np.linalg.norm(goal - state_a.xy)
    assert INTERACT_DISTANCE_M[0] - 1e-9 <= distance <= INTERACT_DISTANCE_M[1] + 1e-9
    assert grid.walkable.is_walkable(goal[None])[0]
    find_path(grid.walkable, state_b.xy, goal)  # B can walk there
    # B standing at the goal, facing A, does not touch A.
    state_goal = initial_state(bodies[1], grid, rng, "B", (goal, float(yaw_of(state_a.xy - goal))))
    proxies = [proxy_at(bodies[0], state_a), proxy_at(bodies[1], state_goal)]
    assert human_penetration(proxies[0], bodies[0].proxy_faces, proxies[1], bodies[1].proxy_faces) == 0.0
    gaps = np.linalg.norm(proxies[0][0, :, None, :2] - proxies[1][0, None, :, :2], axis=-1)
    assert gaps.min() >= APPROACH_CLEARANCE_M
    # ... nor the scene (the door's wall is right there).
    markers = skin(bodies[1], forward_kinematics(bodies[1], np.asarray(state_goal.rotations)[None],
                                                 np.asarray(state_goal.root)[None]), "markers")[0]
    assert grid.sdf.query(markers[markers[:, 2] > 0.12].astype(np.float64)).min() >= 0.0


def _far_state(body, grid, rng, name, xy, minimum_m=2.0):
    """Return a random standing state at least ``minimum_m`` from ``xy`` (2,) (deterministic for ``rng``)."""
    while True:
        state = initial_state(body, grid, rng, name)
        if np.linalg.norm(state.xy - xy) >= minimum_m:
            return state


def _pair(text, action, roles, states, bodies, grid, seed=7):
    tasks = (Task(Order("interact", None, text, "B", role=roles[0], action=action), 0, "A", None, 30.0),
             Task(Order("interact", None, text, "A", role=roles[1], action=action), 0, "B", None, 30.0))
    return get_pair_generator("interaction")(tasks, states, (0, 0), grid, bodies, np.random.default_rng(seed))


def _moved_towards(clips, states):
    """Return how far each partner's pelvis moved towards where the other started, (2,) metres, and the gap."""
    gap = states[1].xy - states[0].xy
    distance = float(np.linalg.norm(gap))
    ends = [np.concatenate([m.root_translation for m in parts])[-1, :2] for parts in clips]
    return np.array([(ends[0] - states[0].xy) @ gap / distance, (ends[1] - states[1].xy) @ -gap / distance]), distance


def test_a_hug_at_the_door_meets_halfway_with_the_bodies_apart(bodies, grid):
    # The paper shot's situation through the pair generator: A at the door, B elsewhere, "they hug".
    rng = np.random.default_rng(7)
    door = initial_state(bodies[0], grid, rng, "A", at_the_door(grid))
    states = (door, _far_state(bodies[1], grid, rng, "B", door.xy))
    clips = _pair("they hug", "hug", ("mutual", "mutual"), states, bodies, grid)
    lead_in = [parts[0] for parts in clips]
    assert lead_in[0].frames == lead_in[1].frames
    proxies = [skin(b, forward_kinematics(b, m.joint_rotations, m.root_translation), "proxy")
               for b, m in zip(bodies, lead_in)]
    assert human_penetration(proxies[0], bodies[0].proxy_faces, proxies[1], bodies[1].proxy_faces) <= 0.05
    # Both walk towards the other, each at least a quarter of the way: they meet between them.
    moved, distance = _moved_towards(clips, states)
    assert distance > 1.5 and (moved >= 0.25 * distance).all(), (moved, distance)
    # Both walk at the same time (not one arriving and waiting): over a second of walking together.
    walking = [np.linalg.norm(np.diff(m.root_translation[:, :2], axis=0), axis=1) * 30.0 > 0.3 for m in lead_in]
    assert (walking[0] & walking[1]).sum() >= 30
    # Nobody walks into the scene; A, who starts facing the door's wall, may brush it with a forearm
    # (3 cm) as it turns away from it (the walk's turn on the spot swings the arms).
    for body, motion, depth_m in zip(bodies, lead_in, (0.035, 0.005)):
        world = forward_kinematics(body, motion.joint_rotations[::5], motion.root_translation[::5])
        assert grid.sdf.query(skin(body, world, "markers").reshape(-1, 3).astype(np.float64)).min() >= -depth_m


@pytest.mark.parametrize("roles", [("actor", "receiver"), ("receiver", "actor")])
def test_in_a_slap_the_actor_comes_to_the_receiver(bodies, grid, roles):
    # The pair generator gets the actor first (the module orders them); here both ways round.
    rng = np.random.default_rng(3)
    first = initial_state(bodies[0], grid, rng, "A")
    states = (first, _far_state(bodies[1], grid, rng, "B", first.xy))
    if roles[0] == "receiver":
        states, bodies = states[::-1], bodies[::-1]
    clips = _pair("slaps", "slap", ("actor", "receiver"), states, bodies, grid, seed=3)
    moved, distance = _moved_towards(clips, states)
    ends = [np.concatenate([m.root_translation for m in parts])[-1, :2] for parts in clips]
    assert distance > 1.5
    assert np.linalg.norm(ends[1] - states[1].xy) <= 0.35, "the receiver only turns (and steps) to face the actor"
    assert moved[0] >= distance - 1.2, (moved, distance)


@pytest.mark.parametrize("gap_m", [0.0, 0.04, 0.3, 3.0])
def test_the_meeting_point_lies_between_the_partners(grid, gap_m):
    # Short paths too (two samples, none within the middle span; 7f5ff53): the point is on the way, on floor.
    from pipeline.motion.generators import meeting_point

    a = grid.walkable.nearest_walkable(np.array([[0.0, 0.0]]))[0]
    b = grid.walkable.nearest_walkable((a + np.array([gap_m, 0.0]))[None])[0]
    point, direction = meeting_point(grid, a, b, "A")
    assert grid.walkable.is_walkable(point[None])[0]
    assert np.isclose(np.linalg.norm(direction), 1.0)
    assert np.linalg.norm(point - a) + np.linalg.norm(point - b) <= np.linalg.norm(b - a) + 0.5 * max(gap_m, 0.1)
    if gap_m >= 0.3:
        assert direction @ (b - a) > 0


def _open_spot(grid, clear_m=1.2):
    """Return a walkable point (2,) of the living room with walkable floor all round it to ``clear_m``."""
    angles = np.radians(np.arange(0, 360, 15))
    for x in np.arange(-3.0, 3.01, 0.1):
        for y in np.arange(-3.0, 3.01, 0.1):
            ring = np.array([x, y]) + np.linspace(0.3, clear_m, 5)[:, None, None] * np.column_stack(
                [np.cos(angles), np.sin(angles)])[None]
            if grid.walkable.is_walkable(np.vstack([[x, y], ring.reshape(-1, 2)])).all():
                return np.array([x, y])
    raise AssertionError("no open floor in the living room")


@pytest.mark.parametrize("seed", range(3))
def test_one_coming_from_behind_is_met_on_its_own_side(seed, bodies, grid):
    """'Mara walks in and stops by the desk. Hugo gets up and hugs her.' (stage probe s91 on main
    0537b7d): Hugo came from behind her, and the goal 1.0-1.2 m in front of her facing made him walk
    through her (pelvises 0.10 m apart). From behind, the goal is on his side of her."""
    rng = np.random.default_rng(seed)
    xy = _open_spot(grid)
    state_a = initial_state(bodies[0], grid, rng, "A", (xy, 0.0))
    behind = xy - 1.2 * facing_of(0.0)
    state_b = initial_state(bodies[1], grid, rng, "B", (grid.walkable.nearest_walkable(behind[None])[0], 0.0))
    assert (state_b.xy - xy) @ facing_of(0.0) < -0.5
    goal = approach_partner(grid, state_a, state_b, rng, "B", bodies)
    assert (goal - xy) @ (state_b.xy - xy) > 0.0, goal
    assert INTERACT_DISTANCE_M[0] - 1e-9 <= np.linalg.norm(goal - xy) <= INTERACT_DISTANCE_M[1] + 1e-9


#: (A's xy, A's body yaw, B's xy, seed) in the living room where upstream's fan (+-90 deg) drew a goal
#: whose floor way from B ran beside A on main 464949b (pelvis path 0.07-0.23 m from her).
PAST_A = [((-1.68, 1.2), -0.828, (1.81, -0.74), 0), ((-1.68, 1.2), -0.828, (1.81, -0.74), 2),
          ((-1.8, -0.96), 2.833, (-0.89, 1.36), 1), ((-0.51, 0.86), 0.123, (-1.86, -1.92), 1),
          ((-1.71, -1.41), 0.159, (1.26, 0.21), 0)]


@pytest.mark.parametrize("a_xy, a_yaw, b_xy, seed", PAST_A)
def test_the_way_to_the_approach_goal_does_not_pass_beside_the_receiver(a_xy, a_yaw, b_xy, seed, bodies, grid):
    """The actor walks to the goal on the floor (``floor_path``, which knows no people): a goal at the
    fan's edge on the far side of the receiver made that way brush past her (session 9's bedroom repro:
    0.18 m). The way to the goal keeps ``PASS_CLEAR_M`` from her, and the goal is upstream's distance from
    her, or a fallback ring's when every draw's way passes beside her."""
    from pipeline.motion.generators import APPROACH_RINGS_M, PASS_CLEAR_M, _sampled, floor_path

    rng = np.random.default_rng(seed)
    state_a = initial_state(bodies[0], grid, rng, "A", (np.array(a_xy), a_yaw))
    state_b = initial_state(bodies[1], grid, rng, "B", (np.array(b_xy), 0.0))
    goal = approach_partner(grid, state_a, state_b, rng, "B", bodies)
    way = _sampled(floor_path(grid, state_b.xy, goal), 0.05)
    assert np.linalg.norm(way - state_a.xy, axis=1).min() >= PASS_CLEAR_M, goal
    radii = np.concatenate(APPROACH_RINGS_M)
    assert radii.min() - 1e-9 <= np.linalg.norm(goal - state_a.xy) <= radii.max() + 1e-9
