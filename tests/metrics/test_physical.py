"""FS, FP, HSP, HHP on synthetic inputs with known answers; the fast inside test against winding numbers."""
import numpy as np
import pytest

from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.metrics.physical import (FOOT_TOUCH_M, SUPPORT_BAND_M, WINDING_INSIDE, foot_penetration, foot_sliding,
                                       foot_support, foot_thresholds, frame_penetration, human_penetration,
                                       inside_mask, is_closed, literal_skate_speeds, scene_penetration, skate_contact,
                                       skate_speeds, skate_summary, winding_numbers)
from pipeline.scene.sdf import SdfGrid
from tests.metrics.hhp_reference import reference_inside_cost

CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_F = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                   [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]])


def _feet(frames, z=0.0):
    markers = np.zeros((frames, 67, 3))
    markers[:, :, 2] = 1.0
    markers[:, list(FOOT_MARKER_INDICES), 2] = z
    return markers


def test_winding_number_inside_outside():
    w = winding_numbers(np.array([[0.5, 0.5, 0.5], [2.0, 0.5, 0.5]]), CUBE_V, CUBE_F)
    assert np.allclose(np.abs(w), [1.0, 0.0], atol=1e-9)


def test_foot_sliding_counts_only_low_slow_markers():
    thresholds = np.zeros(6)
    still = _feet(20)
    assert foot_sliding(still, thresholds) == 0.0
    sliding = _feet(20)
    sliding[:, list(FOOT_MARKER_INDICES), 0] = np.arange(20)[:, None] * 0.01  # 1 cm/frame, on the floor
    assert np.isclose(foot_sliding(sliding, thresholds), 1e-4 / 3)
    lifted = sliding.copy()
    lifted[:, list(FOOT_MARKER_INDICES), 2] = 0.05  # in the air: no contact
    assert foot_sliding(lifted, thresholds) == 0.0


def test_skate_speed_catches_the_sliding_fs_passes():
    thresholds = np.zeros(6)
    sliding = _feet(20)
    sliding[:, list(FOOT_MARKER_INDICES), 0] = np.arange(20)[:, None] * 0.01  # 1 cm/frame, on the floor
    assert foot_sliding(sliding, thresholds) <= 1e-4  # passes the FS gate ...
    summary = skate_summary(skate_speeds(sliding, thresholds, fps=30.0))
    assert np.isclose(summary["skate_p99_cm_s"], 30.0) and np.isclose(summary["skate_mean_cm_s"], 30.0)
    assert skate_summary(skate_speeds(_feet(20), thresholds, fps=30.0))["skate_p99_cm_s"] == 0.0
    # A foot supports when its lowest marker is within FOOT_TOUCH_M of its rest height; its
    # markers within SUPPORT_BAND_M of that lowest one are its support (a heel sliding into
    # its strike with the toes raised is caught; the toes it lifts are not counted).
    heels = [FOOT_MARKER_INDICES[0], FOOT_MARKER_INDICES[3]]
    others = [i for i in FOOT_MARKER_INDICES if i not in heels]
    rolling = sliding.copy()
    rolling[:, others, 2] = SUPPORT_BAND_M - 0.001
    assert len(skate_speeds(rolling, thresholds, fps=30.0)) == 19 * 6
    rolling[:, others, 2] = SUPPORT_BAND_M + 0.001
    speeds = skate_speeds(rolling, thresholds, fps=30.0)
    assert len(speeds) == 19 * 2 and np.allclose(speeds, 30.0)
    # A swing foot skimming the floor at 1 cm (toe clearance of human gait) does not touch it;
    # the literal 2 cm rule (reported beside the gate) counts it.
    skimming = sliding + [0, 0, 0.01]
    assert skate_summary(skate_speeds(skimming, thresholds, fps=30.0))["skate_p99_cm_s"] is None
    literal = skate_summary(literal_skate_speeds(skimming, thresholds, fps=30.0), "skate_literal")
    assert np.isclose(literal["skate_literal_p99_cm_s"], 30.0)


def test_foot_support_follows_the_roll_of_the_foot():
    """Flat: the whole sole; heel strike: the heel; heel-off: ball and toes; swing: nothing."""
    thresholds = np.zeros(6)
    feet = _feet(4)
    right = list(FOOT_MARKER_INDICES[:3])  # heel, toe, ball
    feet[1, right, 2] = [0.0, 0.03, 0.02]  # on the heel
    feet[2, right, 2] = [0.04, 0.0, 0.002]  # on the ball
    feet[3, right, 2] = [0.08, FOOT_TOUCH_M + 0.002, 0.03]  # just off the floor
    support = foot_support(feet, thresholds)
    assert support[:, :3].tolist() == [[True] * 3, [True, False, False], [False, True, True], [False] * 3]
    assert support[:, 3:].all()


def test_real_walking_on_our_body_and_a_sliding_foot():
    """The DeepMimic walks put on our body (feet follow the capture) stand still while they
    support: median <= 2 cm/s, most contact samples slow. Their p99 is not <= 2 cm/s: capture
    jitters 1-2 mm a frame, heels slip for 2-4 frames after they strike, and the clips hold
    one-frame jumps of the landing foot (9 cm sideways at humanoid3d_walk's frame 18); the
    numbers are in bench/skate.py --mocap. Sliding the standing foot 1 cm a frame fails."""
    pytest.importorskip("pybullet_data")
    from pipeline.body.model import build_body
    from pipeline.motion.mocap import WALK_CLIPS, load_clip
    from pipeline.motion.mocap_body import mocap_on_body

    body = build_body(1.0, 2)
    thresholds = foot_thresholds(body)
    for name in (WALK_CLIPS[0], "walker/turn_left1.txt"):
        motion, scale = mocap_on_body(load_clip(name, loops=2 if name in WALK_CLIPS else 1), body)
        assert 0.9 < scale < 1.2
        markers = motion.markers(body)
        speed, contact = skate_contact(markers, thresholds, motion.fps)
        assert contact.mean() > 0.2, name  # stance is found: ~60% of a stride per foot
        assert np.median(speed[contact]) <= 2.0, name
        assert np.mean(speed[contact] <= 2.0) >= 0.55, name
        slid = markers.copy()
        support = foot_support(markers, thresholds)
        feet = np.array(FOOT_MARKER_INDICES)
        drift = np.cumsum(support.any(axis=1)) * 0.01  # every supporting frame slides 1 cm further
        slid[:, feet, 0] += drift[:, None] * support.any(axis=1)[:, None]
        assert np.percentile(skate_speeds(slid, thresholds, motion.fps), 50) >= 25.0, name


def test_foot_penetration_depth():
    assert foot_penetration(_feet(10, 0.0), np.zeros(6)) == 0.0
    assert np.isclose(foot_penetration(_feet(10, -0.01), np.zeros(6)), 0.01)


def test_scene_penetration_counts_markers_inside():
    values = np.ones((4, 4, 4), np.float32)
    values[:2] = -1.0
    sdf = SdfGrid(values=values, origin=np.zeros(3), cell=1.0)
    markers = np.full((3, 67, 3), 3.0)
    markers[0, :5, 0] = 0.0
    assert np.isclose(scene_penetration(markers, sdf), 5 / 3)


def test_human_penetration_zero_apart_positive_overlapping():
    a = np.repeat(CUBE_V[None], 20, axis=0)
    apart = human_penetration(a, CUBE_F, a + [3.0, 0, 0], CUBE_F)
    assert apart == 0.0
    inner_v = np.vstack([CUBE_V * 0.5 + 0.25, [[0.5, 0.5, 0.5]]])
    overlap = human_penetration(a, CUBE_F, np.repeat(inner_v[None], 20, axis=0), CUBE_F)
    assert overlap > 0.0


def test_is_closed():
    assert is_closed(CUBE_F)
    assert not is_closed(CUBE_F[:-1])  # a hole
    assert not is_closed(np.vstack([CUBE_F[:-1], CUBE_F[-1, ::-1]]))  # a flipped triangle


def _reference_inside(points, vertices, faces):
    return np.abs(winding_numbers(points, vertices, faces)) >= WINDING_INSIDE


def test_inside_mask_on_the_cube_surface_and_around():
    """Points on faces, edges and corners (the rays' degenerate cases) and near them decide as winding numbers do."""
    grid = np.array([-0.5, -1e-12, 0.0, 1e-12, 0.25, 0.5, 1 - 1e-12, 1.0, 1 + 1e-12, 1.5])
    points = np.stack(np.meshgrid(grid, grid, grid), axis=-1).reshape(-1, 3)
    for faces in (CUBE_F, CUBE_F[:, ::-1]):  # outward and inward oriented (on the surface, signs of zero differ)
        expected = _reference_inside(points, CUBE_V, faces)
        assert expected.any() and not expected.all()
        assert np.array_equal(inside_mask(points, CUBE_V, faces), expected)


@pytest.fixture(scope="module")
def posed_proxies():
    """Two real bodies' skinned collision proxies, (T, P, 3): one walks through the other, standing."""
    from pipeline.body.kinematics import forward_kinematics
    from pipeline.body.model import build_body
    from pipeline.body.skinning import skin
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    bodies = build_body(0.0, 1), build_body(1.0, 2)
    standing = standing_state(bodies[1], np.zeros(2), 0.0)
    walker = walk(bodies[0], standing_state(bodies[0], np.array([-1.2, 0.08]), 0.0), np.array([[1.2, 0.08]]),
                  30.0, np.random.default_rng(0), speed_mps=1.1)
    frames = walker.frames
    proxies = []
    for body, rotations, root in ((bodies[0], walker.joint_rotations, walker.root_translation),
                                  (bodies[1], np.repeat(standing.rotations[None], frames, 0),
                                   np.repeat(standing.root[None], frames, 0))):
        world = forward_kinematics(body, rotations.astype(np.float64), root.astype(np.float64))
        proxies.append(skin(body, world, "proxy").astype(np.float64))
    return bodies, proxies


def test_inside_mask_matches_winding_numbers_on_posed_proxies(posed_proxies):
    """The fast inside test against thresholded winding numbers, on real proxies passing through each other:
    every vertex of one body against the other, plus points within 1e-9..1e-2 m of the other's surface;
    per frame and batched over frames."""
    bodies, (walker, standing) = posed_proxies
    rng = np.random.default_rng(0)
    faces = bodies[1].proxy_faces
    assert is_closed(faces) and is_closed(bodies[0].proxy_faces)
    points, meshes, expected = [], [], []
    for frame in range(0, len(walker), 4):
        mesh = standing[frame]
        near_surface = mesh + rng.normal(size=mesh.shape) * 10.0 ** rng.uniform(-9, -2, size=(len(mesh), 1))
        for tested, other, other_faces in ((walker[frame], mesh, faces), (near_surface, mesh, faces),
                                           (standing[frame], walker[frame], bodies[0].proxy_faces)):
            reference = _reference_inside(tested, other, other_faces)
            assert np.array_equal(inside_mask(tested, other, other_faces), reference), frame
        points.append(walker[frame])
        meshes.append(frame)
        expected.append(_reference_inside(walker[frame], mesh, faces))
    expected = np.concatenate(expected)
    assert 50 < expected.sum() < len(expected) / 2  # they do pass through each other
    mesh_of = np.repeat(meshes, len(walker[0]))
    assert np.array_equal(inside_mask(np.concatenate(points), standing, faces, mesh_of), expected)


def _reference_hhp(scores) -> float:
    """HHP from the sampled frames' scores as upstream's loop adds them."""
    total, penetrating = 0.0, 0
    for score in scores:
        if score > 0:
            total += score
            penetrating += 1
    return total / penetrating if penetrating else 0.0


def test_human_penetration_is_the_reference_to_the_last_bit(posed_proxies):
    """Per-frame scores and HHP equal upstream's frame-by-frame winding numbers of every vertex, bit for bit."""
    bodies, (walker, standing) = posed_proxies
    faces = bodies[0].proxy_faces, bodies[1].proxy_faces
    frames = np.arange(0, len(walker), 5)
    expected = [reference_inside_cost(walker[f], standing[f], faces[1]) + reference_inside_cost(standing[f], walker[f], faces[0])
                for f in frames]
    assert np.array_equal(frame_penetration(walker[frames], faces[0], standing[frames], faces[1]), expected)
    for stride in (5, 10):
        reference = _reference_hhp(expected[::stride // 5])
        assert reference > 0
        assert human_penetration(walker, faces[0], standing, faces[1], stride) == reference
