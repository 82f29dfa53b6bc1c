"""Seats users bring (issues 14 §3, 15): generated apartments composed by the scene module, every seat
in them sat or lain on, the lying back measured against the composed bed mesh (pillows and duvet)."""
import numpy as np
import pytest
from pxr import Usd, UsdGeom

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.metrics.report import character_metrics, pelvis_positions, seat_check
from pipeline.motion.generators import standing_state
from pipeline.motion.lying import support_height
from pipeline.errors import MotionError
from pipeline.motion.seat import perches, seat_motion, stand_up
from pipeline.motion.types import concatenate
from pipeline.motion.pose import rig_for
from pipeline.scene.navmesh import find_path
from pipeline.scene.vocabulary import canonical_class

#: Apartments with a pillowed bed and a rumpled duvet (105), and a 0.78 m bar stool, a couch and a bed (103);
#: two bar stools 0.27 m apart at a kitchen island (163), two 0.32 m apart with foot rings (106); a settee 1.84 m long between its arms (113); a bench
#: with a coffee table 0.46 m before part of its front (385; the generator keeps 0.45 m free before a seat).
BED_SEED, MIXED_SEED, SETTEE_SEED, BENCH_SEED = 105, 103, 113, 385
STOOLS_SEEDS = (163, 106)
#: Back and buttocks markers, shoulder blades to buttocks (the head rests on the pillow above them).
BACK = ("T8", "LBAK", "RBAK", "LBSH", "RBSH", "LBUM", "RBUM")
def _triangles(stage, prim_path):
    """Return the world triangles (n, 3, 3) of every mesh under ``prim_path`` on the composed stage."""
    cache = UsdGeom.XformCache()
    found = []
    for prim in Usd.PrimRange(stage.GetPrimAtPath(prim_path)):
        if not prim.IsA(UsdGeom.Mesh):
            continue
        mesh = UsdGeom.Mesh(prim)
        points = np.asarray(mesh.GetPointsAttr().Get(), dtype=np.float64)
        matrix = np.asarray(cache.GetLocalToWorldTransform(prim), dtype=np.float64)
        world = points @ matrix[:3, :3] + matrix[3, :3]
        counts = np.asarray(mesh.GetFaceVertexCountsAttr().Get())
        indices = np.asarray(mesh.GetFaceVertexIndicesAttr().Get())
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        for start, count in zip(starts, counts):
            for k in range(1, count - 1):
                found.append(world[indices[[start, start + k, start + k + 1]]])
    return np.array(found)


def _top_below(points, triangles):
    """Return per point (n, 3) the highest triangle surface straight below it (NaN where none), metres."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    tops = np.full(len(points), np.nan)
    for i, p in enumerate(points):
        v0, v1, v2 = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2], p[:2] - a[:, :2]
        det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
        ok = np.abs(det) > 1e-12
        s = np.where(ok, (v2[:, 0] * v1[:, 1] - v2[:, 1] * v1[:, 0]) / np.where(ok, det, 1), -1)
        t = np.where(ok, (v0[:, 0] * v2[:, 1] - v0[:, 1] * v2[:, 0]) / np.where(ok, det, 1), -1)
        inside = (s >= 0) & (t >= 0) & (s + t <= 1)
        z = a[:, 2] + s * (b[:, 2] - a[:, 2]) + t * (c[:, 2] - a[:, 2])
        below = inside & (z <= p[2] + 0.03)
        tops[i] = z[below].max() if below.any() else np.nan
    return tops


def _seat_clip(body, grid, seat, kind):
    walkable = grid.walkable
    cells = walkable.cell_to_world(np.argwhere(walkable.walkable))
    distance = np.linalg.norm(cells - seat.bounds.mean(axis=0)[:2], axis=1)
    ring = cells[(distance > 1.2) & (distance < 2.5)]
    start = standing_state(body, ring[len(ring) // 2], 0.0)
    clips = seat_motion(body, grid, seat, kind, start, 30.0, np.random.default_rng(1), f"X {kind} {seat.name}",
                        walk_path=lambda a, b: find_path(walkable, a, b))
    return clips[-1][1]


@pytest.mark.parametrize("gender", [0.0, 1.0])
def test_lying_back_follows_the_composed_bed_surface(composed, gender):
    """On a bed with pillows and a rumpled duvet, every back marker lies within 10 cm of the bed's
    composed mesh straight below it and none more than 2.5 cm into it (the duvet's folds are solid
    lumps in the SDF the body keeps out of, not compressed: 5 cm holds on a flat mattress, see
    test_gait_transitions); the pelvis rests on what is under it (the lie check passes, judged by
    the body's own depth) and a body lifted 5 cm or 15 cm off it fails that check (3 cm on a flat
    mattress: test_gait_transitions; here the support is the top of the fold beside the pelvis)."""
    stage, grid = composed(BED_SEED)
    body = build_body(gender, 1 if gender == 0.0 else 2)
    bed = next(o for o in grid.objects if o.affordance and "lie" in o.affordance["kinds"])
    lying = _seat_clip(body, grid, bed, "lie")
    world = lying.world(body)[-1:]
    markers = lying.markers(body)[-1]
    back = markers[[body.marker_names.index(n) for n in BACK]]
    gap = back[:, 2] - _top_below(back, _triangles(stage, bed.prim_path))
    check = lying.checks[0]
    pelvis = pelvis_positions(body, world)[0]
    assert seat_check(pelvis, check, body)
    for lift in (0.05, 0.15):
        floating = pelvis + np.array([0.0, 0.0, lift])
        assert not seat_check(floating, {**check, "height_m": support_height(grid, floating)}, body), lift
    assert np.all(np.isfinite(gap)) and gap.max() <= 0.1 and gap.min() >= -0.025, dict(zip(BACK, gap.round(3)))


def test_every_seat_of_a_generated_apartment_is_used(composed):
    """Each seat (a 0.78 m bar stool perched on, a couch, a bed's edge): the pelvis ends on the seat,
    the body keeps out of the scene (HSP <= 0.5) with clean feet (FS <= 1e-4, FP <= 0.005), standing
    up included; perched, the feet are off the floor. (Lying: test_lying_back_follows_the_composed_bed_surface.)"""
    _, grid = composed(MIXED_SEED)
    body = build_body(1.0, 2)
    used = []
    for seat in grid.objects:
        if seat.affordance is not None and "sit" in seat.affordance["kinds"]:
            kind = "sit"
            clip = _seat_clip(body, grid, seat, kind)
            up = stand_up(body, grid, clip.end_state, 30.0, np.random.default_rng(2), f"X stand {seat.name}")
            metrics = character_metrics(concatenate([clip, up]), body, grid)
            assert metrics["sit_success"] == 1.0, (seat.name, kind, metrics["seats"])
            assert metrics["HSP"] <= 0.5 and metrics["FS"] <= 1e-4 and metrics["FP"] <= 0.005, (seat.name, kind, metrics)
            if kind == "sit" and perches(rig_for(body), seat.affordance["seat_height_m"]):
                heels = clip.markers(body)[-1, [body.marker_names.index(n) for n in ("LHEE", "RHEE")], 2]
                assert heels.min() > 0.1, (seat.name, heels)
            used.append((seat.name, kind))
    assert len(used) >= 3, used


@pytest.mark.parametrize("seed", STOOLS_SEEDS)
def test_a_stool_beside_another_is_sat_on_the_way_the_body_fits(composed, seed):
    """Perched on the second stool facing the first, the hanging feet went into it (no clear
    height: the hips ended 0.24 m over the seat, HSP 1.6), or rested on the first's foot ring
    (106: HSP 0.77; the feet were left out of the clearance search); each stool is now sat on the
    first way the seated body keeps out of the scene, feet on its own rung or hanging clear."""
    _, grid = composed(seed)
    stools = [o for o in grid.objects if o.affordance and canonical_class(o.label) == "stool"]
    assert len(stools) == 2
    for stool in stools:
        for gender in (0.0, 1.0):
            body = build_body(gender, 1 if gender == 0.0 else 2)
            metrics = character_metrics(_seat_clip(body, grid, stool, "sit"), body, grid)
            assert metrics["sit_success"] == 1.0 and metrics["HSP"] <= 0.5, (stool.name, gender, metrics["seats"],
                                                                             metrics["HSP"])


def test_lying_along_a_settee_and_a_one_line_refusal_on_an_armchair(composed, grids):
    """"Lies down on the settee": along its length between the arms, head at one end, the pelvis
    on the cushion (the lie check) and the body out of the backrest (HSP <= 0.5); a seat too short
    to lie on even with the knees bent or the legs over an arm (an armchair) is refused in one line
    naming it, both lengths and how far the back would stay off the cushion. (A sofa shorter than
    the body: tests/motion/test_lying_short.py.)"""
    _, grid = composed(SETTEE_SEED)
    (settee,) = [o for o in grid.objects if o.affordance and canonical_class(o.label) == "sofa"]
    body = build_body(1.0, 2)
    lying = _seat_clip(body, grid, settee, "lie")
    metrics = character_metrics(lying, body, grid)
    assert metrics["sit_success"] == 1.0 and metrics["HSP"] <= 0.5, (metrics["seats"], metrics["HSP"])
    world = lying.world(body)[-1]
    head = world[body.joint_index("Head"), :3, 3]
    assert abs(head[2] - pelvis_positions(body, world[None])[0, 2]) < 0.2
    living = grids("living_room")
    start = standing_state(body, np.array([0.0, 0.0]), 0.0)
    with pytest.raises(MotionError, match=r"Armchair is too short to lie on: 0\.\d\d m between its ends, the body is "
                                          r"1\.\d\d m tall and, knees bent or legs over an arm, its back stays 0\.\d\d m"):
        seat_motion(body, living, living.object("Armchair"), "lie", start, 30.0, np.random.default_rng(1), "X lie")


def test_a_bench_with_a_coffee_table_before_part_of_it_is_sat_on_where_the_legs_fit(composed):
    """A bench with a coffee table 0.46 m before part of it (corpus 385): the sitter moves along the
    bench to where the legs fit (was refused: no way of sitting kept the legs out of the table; before
    that the hips ended 0.24 m over the seat, HSP 0.6-0.9): on the seat, out of the scene (HSP <= 0.5,
    standing up included), clean feet, and no marker above the feet over the table's footprint."""
    _, grid = composed(BENCH_SEED)
    (bench,) = [o for o in grid.objects if o.affordance and canonical_class(o.label) == "bench"]
    table = next(o for o in grid.objects if "table" in canonical_class(o.label))
    for gender in (0.0, 1.0):
        body = build_body(gender, 1 if gender == 0.0 else 2)
        clip = _seat_clip(body, grid, bench, "sit")
        up = stand_up(body, grid, clip.end_state, 30.0, np.random.default_rng(2), "X stand")
        metrics = character_metrics(concatenate([clip, up]), body, grid)
        assert metrics["sit_success"] == 1.0 and metrics["HSP"] <= 0.5, (gender, metrics["seats"], metrics["HSP"])
        assert metrics["FS"] <= 1e-4 and metrics["FP"] <= 0.005, metrics
        markers = np.delete(clip.markers(body)[-1], list(FOOT_MARKER_INDICES), axis=0)
        over = np.all((markers[:, :2] > table.bounds[0, :2]) & (markers[:, :2] < table.bounds[1, :2]), axis=1)
        assert not np.any(over & (markers[:, 2] < table.bounds[1, 2] + 0.02)), (gender, markers[over].round(2))
