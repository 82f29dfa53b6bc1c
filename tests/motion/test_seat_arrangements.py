"""Seats in real furniture arrangements (issue 15 §2) on generated apartments composed by the scene
module: a stool pulled out from a kitchen counter, a bed's edge higher than the sitter's knees; and a
sit planned by the walk before it."""
import numpy as np

from pipeline.body.model import build_body
from pipeline.cast.build import character_seed
from pipeline.metrics.report import character_metrics
from pipeline.motion.generators import standing_state
from pipeline.motion.lying import surface_below
from pipeline.motion.pose import yaw_of
from pipeline.motion.seat import SEAT_REST_GAP_M, SLOT_ROOM_M, _room_behind, seat_motion, seat_plan
from pipeline.motion.types import concatenate
from pipeline.scene.navmesh import find_path
from pipeline.scene.vocabulary import canonical_class
from tests.motion.test_seat_corpus import _top_below, _triangles

#: A bar stool pulled out from a counter with open shelves (139);
#: a bed 0.61 m high whose edge a man's thighs rest on before his buttocks do (131).
COUNTER_SEED, HIGH_BED_SEED = 139, 131


def _sit(body, grid, seat, start_xy, seed=1):
    """Return (walk + sit Motion, the seat clip) of sitting on ``seat`` from ``start_xy`` (2,)."""
    start = standing_state(body, grid.walkable.nearest_walkable(np.asarray(start_xy)[None])[0], 0.0)
    clips = seat_motion(body, grid, seat, "sit", start, 30.0, np.random.default_rng(seed), f"X sit {seat.name}",
                        walk_path=lambda a, b: find_path(grid.walkable, a, b))
    return concatenate([clip for _, clip in clips]), clips[-1][1]


def test_a_stool_pulled_out_from_a_counter_is_sat_on_facing_it(composed):
    """A bar stool whose seat is 0.16 m deep in front of its backrest, pulled out from a counter by the
    scene module: sat on facing the counter with the pelvis 0.038 m forward, walk and sit out of the
    scene. Before, the forward steps of 0.04 m went past the room the seat has (every way was refused
    naming the counter), and a seated height that lifts the hips onto the backrest's top counted as
    clear and resting (pelvis 0.25 m over the seat)."""
    _, grid = composed(COUNTER_SEED)
    (stool,) = [o for o in grid.objects if o.affordance and canonical_class(o.label) == "stool"]
    counters = [o for o in grid.objects if canonical_class(o.label) == "counter"]
    centre = stool.bounds.mean(axis=0)[:2]
    counter = min(counters, key=lambda o: np.linalg.norm(o.bounds.mean(axis=0)[:2] - centre))
    body = build_body(1.0, character_seed(COUNTER_SEED, "Amy"))
    whole, sat = _sit(body, grid, stool, centre + np.array([-0.9, 2.4]))
    metrics = character_metrics(whole, body, grid)
    assert metrics["sit_success"] == 1.0 and metrics["HSP"] <= 0.5, (metrics["seats"], metrics["HSP"])
    toward = counter.bounds.mean(axis=0)[:2] - centre
    assert np.asarray(sat.end_state.seated.facing) @ (toward / np.linalg.norm(toward)) > 0.9


def test_a_high_bed_edge_is_sat_on_with_the_buttocks_on_the_mattress_from_its_open_side(composed):
    """A bed 0.61 m high, one long side 0.57 m from a wall (corpus 131 plot 1, Jack coming from the
    foot end): he went into the slot (arms into the wall while walking, HSP 0.4-1.5 over the walk), and
    his thighs met the mattress near its edge first: the pelvis was held 0.12 m over the seat, the
    buttocks 7 cm over the mattress (the sit check failed). Now he takes the open side and moves the
    pelvis forward until the buttocks rest: within ``SEAT_REST_GAP_M`` + 1 cm of the composed mattress
    mesh under them (the SDF trace the sit measures it by agrees within 2 cm), out of the scene."""
    stage, grid = composed(HIGH_BED_SEED)
    bed = next(o for o in grid.objects if o.affordance and "lie" in o.affordance["kinds"])
    body = build_body(0.0, character_seed(HIGH_BED_SEED, "Jack"))
    foot_end = np.array([bed.bounds[:, 0].mean(), bed.bounds[0, 1] - 0.4])
    whole, sat = _sit(body, grid, bed, foot_end)
    metrics = character_metrics(whole, body, grid)
    assert metrics["sit_success"] == 1.0 and metrics["HSP"] <= 0.2, (metrics["seats"], metrics["HSP"])
    seated = sat.end_state.seated
    assert _room_behind(grid, {"stand_xy": seated.stand_xy, "facing": seated.facing}) >= SLOT_ROOM_M
    markers = sat.markers(body)[-1]
    buttocks = markers[[body.marker_names.index(n) for n in ("LBUM", "RBUM")]]
    gap = buttocks[:, 2] - _top_below(buttocks, _triangles(stage, bed.prim_path))
    assert np.all(np.isfinite(gap)) and gap.max() <= SEAT_REST_GAP_M + 0.01, gap.round(3)
    traced = buttocks[:, 2] - surface_below(grid, buttocks)
    assert np.all(np.abs(traced - gap) < 0.02), (traced, gap)


def test_a_plan_made_before_the_walk_sits_down_at_once_on_its_stand_spot(body, grids):
    """A walk that ends where :func:`seat_plan` said (the stand spot, facing the seat's way) sits down
    without a second approach: one clip, the same seated pose as planning at the sit; from anywhere
    else the approach walks to the plan's point and stand spot first; a plan for another seat top (a
    sofa narrowed to its free part after the walk) is not used."""
    grid = grids("living_room")
    sofa = grid.object("Sofa")
    start = standing_state(body, np.array([-1.5, -1.0]), 0.3)
    planned = seat_plan(body, grid, sofa, "sit", start, np.random.default_rng(4), "X sit")
    whole = seat_motion(body, grid, sofa, "sit", start, 30.0, np.random.default_rng(4), "X sit",
                        walk_path=lambda a, b: find_path(grid.walkable, a, b))
    layout = planned["layout"]
    there = standing_state(body, layout["stand_xy"], float(yaw_of(layout["facing"])))
    at_once = seat_motion(body, grid, sofa, "sit", there, 30.0, np.random.default_rng(9), "X sit", plan=planned)
    assert [name for name, _ in at_once] == ["seat"] and [name for name, _ in whole] == ["locomotion", "seat"]
    assert np.allclose(at_once[-1][1].root_translation[-1], whole[-1][1].root_translation[-1], atol=1e-4)
    elsewhere = seat_motion(body, grid, sofa, "sit", start, 30.0, np.random.default_rng(9), "X sit",
                            walk_path=lambda a, b: find_path(grid.walkable, a, b), plan=planned)
    walked = elsewhere[0][1].root_translation[:, :2]
    assert [name for name, _ in elsewhere] == ["locomotion", "seat"]
    assert np.linalg.norm(walked - planned["point"], axis=1).min() < 0.15
    assert np.linalg.norm(walked[-1] - layout["stand_xy"]) < 0.05
    armchair = grid.object("Armchair")
    other = seat_motion(body, grid, armchair, "sit", there, 30.0, np.random.default_rng(9), "X sit",
                        walk_path=lambda a, b: find_path(grid.walkable, a, b), plan=planned)
    assert other[-1][1].end_state.seated.prim_path == armchair.prim_path and len(other) == 2
