"""Seats of any shape (issue 15 §2, fresh scenes nobody tuned on): an L-shaped sofa's seat-top polygon
is the convex hull of its top and spans the floor in its inner corner; the sitter must sit on the
cushions, not on air in front of them."""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.metrics.report import pelvis_positions, seat_check
from pipeline.motion.generators import standing_state
from pipeline.motion.pose import rig_for
from pipeline.motion.lying import surface_below
from pipeline.motion.seat import seat_motion, seat_plan, sit_down
from pipeline.motion.seat_top import band_front, over_seat_top, seat_top_cells
from pipeline.scene.affordance import estimate_affordance
from pipeline.scene.navmesh import find_path
from pipeline.scene.procedural import FLOOR, WOOD, box
from pipeline.scene.room import Room, SceneObject
from tests.motion.test_seat_corpus import _top_below, _triangles
from tests.scenes.conftest import room_grid

#: Corpus 302: a settee with a chaise (Sofa, facing -y; the main part's front edge at y ~3.45 m,
#: the chaise's at ~2.8 m, the hull's edge running diagonally between them: the fresh bench shot
#: 302:0 sat on the floor in front of the main part). Corpus 307: an L-shaped Couch facing -x (a
#: 6-corner polygon; 307:1 the same). (seed, prim, a start in front of it, metres).
L_SOFAS = [(302, "/Shot/Scene/Sofa", (2.2, 1.9)), (307, "/Shot/Scene/Couch", (5.6, 3.8))]


@pytest.mark.parametrize("seed,prim,start", L_SOFAS)
def test_an_l_shaped_sofa_is_sat_on_its_cushions(composed, seed, prim, start):
    """Sitting down on an L-shaped sofa from in front of it: the buttocks end resting on the sofa's
    composed mesh (within 6 cm of its seat height straight below them), not over its inner corner's floor."""
    stage, grid = composed(seed)
    seat = next(o for o in grid.objects if o.prim_path == prim)
    body = build_body(1.0, 2)
    begin = standing_state(body, np.array(start), 0.0)
    clips = seat_motion(body, grid, seat, "sit", begin, 30.0, np.random.default_rng(3), f"Amy sit {seat.name}",
                        walk_path=lambda a, b: find_path(grid.walkable, a, b))
    motion = clips[-1][1]
    world = forward_kinematics(body, motion.joint_rotations[-1:], motion.root_translation[-1:])
    markers = skin(body, world, "markers")[0].astype(np.float64)
    buttocks = markers[[body.marker_names.index(n) for n in ("LBUM", "RBUM")]]
    tops = _top_below(buttocks, _triangles(stage, prim))
    height = float(seat.affordance["seat_height_m"])
    assert np.all(np.abs(tops - height) <= 0.06), (
        f"{prim}: under the buttocks {buttocks[:, :2].round(2).tolist()} the sofa's top is {tops} "
        f"(seat {height:.2f} m; NaN: nothing of the sofa, the floor)")
    pelvis = pelvis_positions(body, world)[0]
    assert pelvis[2] - height < 0.15
    assert seat_check(pelvis, motion.checks[0], body, grid)  # over the seat top's cells, not only the hull


def test_band_front_follows_the_cushions_not_the_hull(composed):
    """On corpus 302's settee the front edge across the main part (x 1.8-2.6 m) is its own (~3.45 m),
    across the chaise (x ~3.2 m) the chaise's (~2.8 m); the hull's front is the chaise's for every band."""
    _, grid = composed(302)
    seat = next(o for o in grid.objects if o.prim_path == "/Shot/Scene/Sofa")
    surface = np.asarray(seat.affordance["surface"])
    cells = seat_top_cells(grid, surface, float(seat.affordance["seat_height_m"]))
    forward = np.array([0.0, -1.0])
    # lateral = forward turned +90 degrees = (1, 0): along is x.
    main, chaise = -band_front(cells, surface, forward, 2.2), -band_front(cells, surface, forward, 3.2)
    assert 3.35 <= main <= 3.55 and 2.7 <= chaise <= 2.9
    assert main - surface[:, 1].min() > 0.5


def test_seat_check_judges_the_seat_top_not_the_hull(composed):
    """The metric's "on the seat": at y 3.6 m corpus 307's Couch (facing -x) holds its seat top at
    x 7.0-7.45 m, and its seat-top polygon (the convex hull) reaches x 6.64 m over the inner
    corner's floor. A pelvis at seat height over that floor (x 6.8 m) fails, over the cushions
    (x 7.2 m) it passes. Judged by the polygon alone, both pass."""
    _, grid = composed(307)
    seat = next(o for o in grid.objects if o.prim_path == "/Shot/Scene/Couch")
    height = float(seat.affordance["seat_height_m"])
    check = {"kind": "seat", "surface": np.asarray(seat.affordance["surface"]), "height_m": height}
    body = build_body(1.0, 2)
    cushion, corner = np.array([7.2, 3.6, height + 0.09]), np.array([6.8, 3.6, height + 0.09])
    assert seat_check(cushion, check, body) and seat_check(corner, check, body)  # the hull holds both
    assert seat_check(cushion, check, body, grid)
    assert not seat_check(corner, check, body, grid)


def test_lying_along_an_l_shaped_sofa_lies_on_its_cushions(composed):
    """'Amy lies down on the couch' (corpus 307, L-shaped, facing -x): the fitted lying pose has the
    couch's seat top under both buttocks and the spine (T8), not its inner corner's floor (before:
    the body's middle lay on the hull's front, the right buttock and shoulder over the floor), and
    the way onto it sits down on the cushions (the sit-down spot over a seat-top cell)."""
    _, grid = composed(307)
    seat = next(o for o in grid.objects if o.prim_path == "/Shot/Scene/Couch")
    surface, height = np.asarray(seat.affordance["surface"]), float(seat.affordance["seat_height_m"])
    body = build_body(1.0, 2)
    plan = seat_plan(body, grid, seat, "lie", standing_state(body, np.array([5.6, 3.8]), 0.0),
                     np.random.default_rng(0), "Amy lie Couch")
    rotations, root = plan["lying"]
    markers = skin(body, forward_kinematics(body, np.asarray(rotations)[None], np.asarray(root)[None]), "markers")[0]
    back = markers[[body.marker_names.index(n) for n in ("LBUM", "RBUM", "T8")]].astype(np.float64)
    below = surface_below(grid, back)
    assert np.all(below > height - 0.05), f"under {back[:, :2].round(2).tolist()} the top is {below.round(2)}"
    assert over_seat_top(grid, surface, height, plan["layout"]["seat_xy"])


def _corner_sofa_room():
    """A corner sofa of boxes (z up, metres; seat top 0.36 m) facing +x, as the lead's hand-built flat's
    Sofa_Corner: a wing along y (seat x 0.35-1.1, y 0-1.05, backrest x 0-0.35, an arm at y 0-0.15)
    and a wing along x (seat x 0.35-2.3, y 1.05-1.7, backrest behind it); its seat-top polygon, the
    convex hull, spans the floor of the inner corner (x 1.1-2.3, y 0.15-1.05)."""
    parts = [box((0.0, 0.0, 0.0), (1.1, 1.7, 0.36), WOOD), box((0.0, 1.05, 0.0), (2.3, 1.7, 0.36), WOOD),
             box((0.0, 0.0, 0.36), (0.35, 2.05, 0.8), WOOD), box((0.0, 1.7, 0.36), (2.3, 2.05, 0.8), WOOD),
             box((0.35, 0.0, 0.36), (1.1, 0.15, 0.6), WOOD)]
    sofa = SceneObject("Sofa_Corner", "sofa", parts, np.eye(4))
    sofa.affordance = estimate_affordance(sofa)
    floor = SceneObject("Floor", "floor", [box((-0.5, -1.5, -0.05), (3.5, 2.5, 0.0), FLOOR)], np.eye(4))
    return Room("corner", [floor, sofa], [], np.array([[-0.5, -1.5, 0.0], [3.5, 2.5, 2.5]]))


def test_a_corner_sofa_is_sat_on_its_wing_not_on_the_inner_corner():
    """'Tom is sitting on the corner sofa' (seated from frame 0): hips drawn beside the inner corner
    (the other wing within the hips' band) took that wing's end (x 2.3 m) for the front edge, and the
    seated pelvis went out over the corner's floor (the lead's flat: pelvis 0.25 m over the seat,
    sit 0, HSP 0.57). Now the front is the wing's the thighs rest on, and every draw's buttocks rest
    on the sofa (seat top straight under both)."""
    grid = room_grid(_corner_sofa_room())
    seat = grid.object("Sofa_Corner")
    surface, height = np.asarray(seat.affordance["surface"]), float(seat.affordance["seat_height_m"])
    cells = seat_top_cells(grid, surface, height)
    assert abs(band_front(cells, surface, np.array([1.0, 0.0]), 0.95) - 1.1) <= 0.05  # lateral (0, 1): along is y
    body = build_body(0.0, 0)
    rig = rig_for(body)
    for draw in range(4):
        plan = seat_plan(body, grid, seat, "sit", standing_state(body, np.array([2.5, 0.0]), np.pi),
                         np.random.default_rng(draw), "Tom order 0 (start)", seated_start=True)
        rotations, root = sit_down(rig, grid, plan["layout"], plan["nominal"], 10.0)
        markers = skin(body, forward_kinematics(body, rotations[-1:], root[-1:]), "markers")[0].astype(np.float64)
        buttocks = markers[[body.marker_names.index(n) for n in ("LBUM", "RBUM")]]
        assert np.all(surface_below(grid, buttocks) > height - 0.05), (draw, buttocks[:, :2].round(2).tolist())
