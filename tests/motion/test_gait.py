"""Gait figures (pipeline.metrics.gait) on the DeepMimic walk clips, and on our locomotion."""
import numpy as np
import pytest

from pipeline.metrics.gait import aligned_rms, gait_figures, heel_strikes, knee_flexion, misses, walking_runs
from pipeline.motion.mocap import WALK_CLIPS, load_clip


@pytest.fixture(scope="module")
def mocap():
    return {name: load_clip(name, loops=4) for name in WALK_CLIPS}


def test_knee_flexion_of_straight_and_right_angled_legs():
    hips = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    knees = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.5]])
    ankles = np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.5]])
    assert np.allclose(knee_flexion(hips, knees, ankles), [0.0, 90.0], atol=1e-9)


def test_mocap_walk_figures_match_the_issue_table(mocap):
    """Issue 14's mocap column: heel strike 3.3-3.4 deg, swing peak 75-78 deg, pelvis 2.8-3.2 cm, 1.24 m stride."""
    clip = mocap["humanoid3d_walk.txt"]
    figures = gait_figures(clip.pelvis, clip.hips, clip.knees, clip.ankles, clip.fps)
    assert figures["knee_p2_deg"] == pytest.approx(3.4, abs=0.1)
    assert figures["knee_p98_deg"] == pytest.approx(77.8, abs=0.5)
    assert figures["pelvis_range_cm"] == pytest.approx(2.8, abs=0.1)
    assert figures["stride_m"] == pytest.approx(1.24, abs=0.01)
    assert figures["period_s"] == pytest.approx(1.27, abs=0.04)
    # Heel strikes are where the knee is straightest, once a stride per foot.
    assert figures["knee_at_strike_deg"] == pytest.approx(figures["knee_p2_deg"], abs=1.0)
    assert figures["strides"] == 6
    assert misses(figures) == []


def test_the_two_mocap_walks_agree_within_the_rms_target(mocap):
    reference = gait_figures(*_figures_args(mocap["humanoid3d_walk.txt"]))["knee_cycle"]
    other = gait_figures(*_figures_args(mocap["walker/0walk_forward.txt"]), reference_cycle=reference)
    assert other["knee_rms_deg"] < 5.0
    assert aligned_rms(np.roll(reference, 17), reference) == pytest.approx(0.0, abs=1e-9)


def test_walking_runs_and_strikes_on_the_tiled_clip(mocap):
    clip = mocap["humanoid3d_walk.txt"]
    # One run: all of it but the ends, where the smoothed speed sees the clip stop.
    (start, end), = walking_runs(clip.pelvis, clip.fps)
    assert start <= 10 and end >= len(clip.pelvis) - 10
    strikes = heel_strikes(clip.ankles[:, 0], clip.pelvis, clip.fps)
    assert np.allclose(np.diff(strikes), 38)


def _figures_args(clip):
    return clip.pelvis, clip.hips, clip.knees, clip.ankles, clip.fps


def _straight_walk(body, speed):
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    start = standing_state(body, np.zeros(2), 0.0)
    return walk(body, start, np.array([[0.0, -6.0]]), 30.0, np.random.default_rng(0), speed_mps=speed)


def _legs(body, motion):
    world = motion.world(body)
    joints = [np.stack([world[:, body.joint_index(f"{side}{part}"), :3, 3] for side in ("Left", "Right")], axis=1)
              for part in ("UpLeg", "Leg", "Foot")]
    return (joints[0].mean(axis=1), *joints)


@pytest.fixture(scope="module")
def female():
    from pipeline.body.model import build_body

    return build_body(1.0, 2)


@pytest.mark.parametrize("speed", [1.0, 1.3])
def test_straight_walk_meets_the_issue_targets_against_mocap(body, female, mocap, speed):
    """Issue 14's acceptance figures on a 6 m walk of both bodies: knees nearly straight at heel
    strike, 60-80 deg in swing, pelvis within 4.5 cm per stride, knee curve within 10 deg RMS of the
    mocap cycle; the feet stay planted (FS, FP)."""
    from pipeline.metrics.physical import (foot_penetration, foot_sliding, foot_thresholds, skate_speeds,
                                           skate_summary)

    reference = gait_figures(*_figures_args(mocap["humanoid3d_walk.txt"]))["knee_cycle"]
    for walker in (body, female):
        motion = _straight_walk(walker, speed)
        pelvis, hips, knees, ankles = _legs(walker, motion)
        (start, end), = walking_runs(pelvis, motion.fps)
        figures = gait_figures(pelvis[start:end], hips[start:end], knees[start:end], ankles[start:end],
                               motion.fps, reference)
        assert figures["strides"] >= 4
        assert misses(figures) == [], figures
        assert figures["knee_p2_deg"] > 2.0  # straight, never locked
        markers = motion.markers(walker)
        assert foot_sliding(markers, foot_thresholds(walker)) <= 1e-4
        assert foot_penetration(markers, foot_thresholds(walker)) <= 0.005
        # Swing toes clear the floor (they used to scrape it in mid-swing); heels still skim it
        # into heel strike (issue 19's gate, p99 <= 2 cm/s, is not met: p99 ~150-200 cm/s).
        skate = skate_summary(skate_speeds(markers, foot_thresholds(walker), motion.fps))
        assert skate["skate_mean_cm_s"] <= 5.0, skate


@pytest.mark.parametrize("path, turn", [([[0.0, -2.6]], 90), ([[0.0, -2.6]], 180), ([[0.0, -3.0]], 0),
                                        ([[0.0, -3.0], [1.0, -3.0], [1.0, 0.0]], 0)])
def test_starts_stops_and_turns_meet_the_issue_targets(body, female, mocap, path, turn):
    """Short walks from standing that are mostly speeding up, turning and slowing down: every
    walking run's strides meet the issue's pelvis and knee-curve targets (the first step is a full
    one, no overreach dropping the pelvis), and the knee percentiles over all of a body's walking
    frames (a run of one stride holds two heel strikes among ~90 knee samples: its own 2nd
    percentile is not a heel strike's)."""
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    reference = gait_figures(*_figures_args(mocap["humanoid3d_walk.txt"]))["knee_cycle"]
    strides = 0
    for walker in (body, female):
        flexion = []
        for speed in (1.05, 1.3):
            start = standing_state(walker, np.zeros(2), np.radians(turn))
            motion = walk(walker, start, np.array(path), 30.0, np.random.default_rng(0), speed_mps=speed)
            pelvis, hips, knees, ankles = _legs(walker, motion)
            for a, b in walking_runs(pelvis, motion.fps):
                figures = gait_figures(pelvis[a:b], hips[a:b], knees[a:b], ankles[a:b], motion.fps, reference)
                strided = {k: figures[k] for k in ("pelvis_range_cm", "knee_rms_deg", "stride_m", "leg_m")}
                assert misses(strided) == [], figures
                flexion.append(knee_flexion(hips[a:b], knees[a:b], ankles[a:b]).ravel())
                strides += figures["strides"]
        pooled = np.concatenate(flexion)
        assert misses({"knee_p2_deg": np.percentile(pooled, 2), "knee_p98_deg": np.percentile(pooled, 98)}) == []
    assert strides >= 2


def test_walkers_slow_down_for_sharp_corners(body):
    """Round a U turn's two right angles slower than along its straight legs (no full-speed
    whip round a point); the corners are rounded, the ends reached."""
    from pipeline.metrics.gait import pelvis_speed
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    path = np.array([[0.0, -3.0], [1.2, -3.0], [1.2, 0.0]])
    motion = walk(body, standing_state(body, np.zeros(2), 0.0), path, 30.0, np.random.default_rng(0), speed_mps=1.3)
    pelvis = _legs(body, motion)[0]
    speed = pelvis_speed(pelvis, motion.fps)
    near = lambda corner: np.linalg.norm(pelvis[:, :2] - corner, axis=1) < 0.35  # noqa: E731
    straight = np.linalg.norm(pelvis[:, :2] - [0.0, -1.5], axis=1) < 0.2
    for corner in path[:2]:
        assert speed[near(corner)].min() < 0.75 * speed[straight].max()
    assert speed[straight].max() > 1.15
    assert np.linalg.norm(pelvis[-1, :2] - path[-1]) < 0.05


def test_cadence_and_stride_grow_with_speed(body):
    """Stride length and cadence both rise with speed (not a fixed step period)."""
    periods, strides = [], []
    for speed in (0.9, 1.3):
        motion = _straight_walk(body, speed)
        pelvis, hips, knees, ankles = _legs(body, motion)
        (start, end), = walking_runs(pelvis, motion.fps)
        figures = gait_figures(pelvis[start:end], hips[start:end], knees[start:end], ankles[start:end], motion.fps)
        periods.append(figures["period_s"])
        strides.append(figures["stride_m"])
    assert strides[1] > strides[0] + 0.08
    assert periods[1] < periods[0] - 0.06


def test_locomotion_tables_are_the_mocap_cycle(mocap):
    """The stance/swing tables in locomotion.py are samples of humanoid3d_walk (left foot, one stride)."""
    from pipeline.motion import locomotion as loco

    clip = mocap["humanoid3d_walk.txt"]
    strikes = heel_strikes(clip.ankles[:, 0], clip.pelvis, clip.fps)
    a, b = strikes[0], strikes[1]
    phase = (np.arange(a, b + 1) - a) / (b - a)
    flexion = knee_flexion(clip.hips, clip.knees, clip.ankles)[a:b + 1, 0]
    ankle = clip.ankles[a:b + 1, 0]
    leg = float(np.linalg.norm(clip.hips[0, 0] - clip.knees[0, 0]) + np.linalg.norm(clip.knees[0, 0] - clip.ankles[0, 0]))
    flat = np.median(ankle[(phase > 0.1) & (phase < 0.3), 2])
    assert np.allclose(np.interp(loco.STANCE_PHASE, phase, flexion), loco.STANCE_KNEE_DEG, atol=0.15)
    swing_phase = 0.6 + 0.4 * loco.SWING_PHASE
    assert np.allclose(np.interp(swing_phase, phase, (ankle[:, 2] - flat) / leg), loco.SWING_RISE, atol=2e-4)
    progress = (ankle[:, 0] - ankle[0, 0]) / (ankle[-1, 0] - ankle[0, 0])
    at_lift = np.interp(0.6, phase, progress)
    assert np.allclose((np.interp(swing_phase, phase, progress) - at_lift) / (1 - at_lift), loco.SWING_PROGRESS,
                       atol=2e-3)
    # Foot pitch: the ankle -> foot-box-centre direction, toes up +, relative to its flat stance.
    foot = clip.feet[a:b + 1, 0] - ankle
    pitch = np.degrees(np.arctan2(foot[:, 2], foot[:, 0]))
    pitch -= np.median(pitch[(phase > 0.15) & (phase < 0.3)])
    assert np.allclose(np.interp(loco.STANCE_PHASE, phase, pitch), loco.STANCE_PITCH_DEG, atol=0.15)
    assert np.allclose(np.interp(swing_phase, phase, pitch), loco.SWING_PITCH_DEG, atol=0.15)


def _paced_walk(body, pace, seed=0):
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    start = standing_state(body, np.zeros(2), 0.0)
    return walk(body, start, np.array([[0.0, -7.0]]), 30.0, np.random.default_rng(seed), pace=pace)


def _stance_share(body, motion):
    """Share of a stride the left foot stands (its toe tips slower than 0.3 m/s: a heel-off rolls
    onto them), over the strides between the walk's second and last-but-one footfall (not the
    start and stop)."""
    tips = motion.markers(body)[:, body.marker_names.index("LTOE")]
    standing = np.linalg.norm(np.diff(tips[:, :2], axis=0), axis=1) * motion.fps < 0.3
    edges = np.flatnonzero(np.diff(np.concatenate([[0], standing.astype(np.int8), [0]])))
    starts, ends = edges[::2][2:-2], edges[1::2][2:-2]
    return float(np.mean(ends[:-1] - starts[:-1]) / np.mean(np.diff(starts)))


def test_pace_sets_speed_stride_cadence_and_stance(body, female, mocap):
    """The plot's pace: a slow walk (0.5) takes shorter, slower steps and stands longer on each
    foot; a stroll (0.75), an ordinary walk and a brisk one (1.5) are ever faster, with longer
    strides and a higher cadence, and meet the issue's gait targets (walking runs: > 0.8 m/s)."""
    reference = gait_figures(*_figures_args(mocap["humanoid3d_walk.txt"]))["knee_cycle"]
    for walker in (body, female):
        durations, strides, periods, stances = [], [], [], []
        for pace in (0.5, 0.75, 1.0, 1.5):
            motion = _paced_walk(walker, pace)
            pelvis, hips, knees, ankles = _legs(walker, motion)
            figures = gait_figures(pelvis, hips, knees, ankles, motion.fps)
            durations.append(motion.frames / motion.fps)
            strides.append(figures["stride_m"])
            periods.append(figures["period_s"])
            stances.append(_stance_share(walker, motion))
            for a, b in walking_runs(pelvis, motion.fps):
                run = gait_figures(pelvis[a:b], hips[a:b], knees[a:b], ankles[a:b], motion.fps, reference)
                assert misses(run) == [], (pace, run)
            assert [c for c in motion.checks if c["kind"] == "pace"] == []
        assert np.all(np.diff(durations) < -0.3), durations
        assert np.all(np.diff(strides) > 0.03), strides
        assert np.all(np.diff(periods) < -0.03), periods
        assert stances[0] > stances[2] + 0.03 and stances[3] < stances[2], stances


def test_a_pace_beyond_running_is_clamped_and_reported(body):
    """A pace past the walk-run transition runs; faster than Froude MAX_RUN_FROUDE it is clamped there,
    with a ``pace`` check naming both speeds (the build prints it); pace 1.5 and 2 play as asked."""
    from pipeline.metrics.gait import pelvis_speed
    from pipeline.motion.locomotion import GRAVITY, MAX_RUN_FROUDE
    from pipeline.motion.module import pace_line
    from pipeline.motion.pose import rig_for

    fastest = np.sqrt(MAX_RUN_FROUDE * GRAVITY * rig_for(body).leg_length)
    (check,) = [c for c in _paced_walk(body, 3.5).checks if c["kind"] == "pace"]
    assert check["played_mps"] == pytest.approx(fastest, abs=1e-3) and check["asked_mps"] > 3.5
    assert check["gait"] == "run" and "ran at" in pace_line({**check, "character": "Jack", "order_index": 0})
    for pace in (1.5, 2.0):
        motion = _paced_walk(body, pace)
        assert [c for c in motion.checks if c["kind"] == "pace"] == []
        assert pelvis_speed(_legs(body, motion)[0], motion.fps).max() > 1.5


def test_pace_2_runs_like_the_mocap_run(body, female):
    """Pace 2 ("runs", "jogs"): a run with a flight between footfalls, knees like the capture's run
    (strike ~20 deg, swing peak ~105), a running cadence and pelvis range, feet planted; the brisk
    walk (pace 1.5) is the broken input: no flight, a walking swing."""
    from pipeline.metrics.physical import foot_penetration, foot_support, foot_thresholds, skate_speeds

    clip = load_clip("humanoid3d_run.txt", loops=4)
    run = gait_figures(*_figures_args(clip))
    for walker in (body, female):
        thresholds = foot_thresholds(walker)
        figures = {}
        for pace in (1.5, 2.0):
            motion = _paced_walk(walker, pace)
            markers = motion.markers(walker)
            pelvis, hips, knees, ankles = _legs(walker, motion)
            a, b = max(walking_runs(pelvis, motion.fps), key=lambda r: r[1] - r[0])
            standing = foot_support(markers, thresholds).reshape(len(markers), 2, 3).any(axis=2)
            figures[pace] = {**gait_figures(pelvis[a:b], hips[a:b], knees[a:b], ankles[a:b], motion.fps,
                                            run["knee_cycle"]),
                             "flight": float(np.mean(~standing[a:b].any(axis=1))),
                             "skate_p99": float(np.percentile(skate_speeds(markers, thresholds, motion.fps), 99)),
                             "FP": foot_penetration(markers, thresholds)}
        ran, walked = figures[2.0], figures[1.5]
        assert 0.2 <= ran["flight"] <= 0.45 and walked["flight"] == 0.0, figures
        assert abs(ran["knee_p98_deg"] - run["knee_p98_deg"]) <= 10 and walked["knee_p98_deg"] < 85, figures
        assert 10 <= ran["knee_at_strike_deg"] <= 30 and ran["knee_rms_deg"] <= 15, figures
        assert 130 <= 120 / ran["period_s"] <= 170 and 6 <= ran["pelvis_range_cm"] <= 14, figures
        assert ran["skate_p99"] <= 2.0 and ran["FP"] <= 0.005, figures


def test_arm_swing_and_trunk_rotation_grow_with_speed(body):
    """From a slow walk through a stroll, an ordinary and a brisk walk to a run (pace 0.5 .. 2), the
    upper arm swings through a wider angle and the chest turns further against the pelvis, which
    itself rotates more; the wrist's fore-aft swing about the pelvis grows over the walks (a run's
    bent elbows keep the hand nearer: its arm swings wider)."""
    from pipeline.motion.gaze import joint_forward

    arms, chests, pelvises, wrists = [], [], [], []
    for pace in (0.5, 0.75, 1.0, 1.5, 2.0):
        motion = _paced_walk(body, pace)
        world = motion.world(body)
        pelvis = world[:, 0, :3, 3]
        middle = (pelvis[:, 1] < -2.0) & (pelvis[:, 1] > -5.0)
        arm = (world[middle, body.joint_index("LeftForeArm"), :3, 3]
               - world[middle, body.joint_index("LeftArm"), :3, 3])
        forward = joint_forward(body, world, "Spine2")[middle]
        arms.append(np.ptp(np.degrees(np.arctan2(np.sum(arm * forward, axis=1), -arm[:, 2]))))
        yaw = lambda joint: np.unwrap(np.arctan2(*joint_forward(body, world, joint)[middle, :2].T[::-1]))  # noqa: E731
        chests.append(np.degrees(np.ptp(yaw("Spine2") - yaw("Hips"))))
        pelvises.append(np.degrees(np.ptp(yaw("Hips"))))
        wrists.append(np.ptp(world[middle, body.joint_index("LeftHand"), 1, 3] - pelvis[middle, 1]))
    assert np.all(np.diff(arms) > 3.0), arms
    assert np.all(np.diff(chests) > 1.0), chests
    assert np.all(np.diff(pelvises) > 1.0), pelvises
    assert np.all(np.diff(wrists[:4]) > 0.03), wrists


def test_tiptoe_walks_on_the_balls_of_the_feet(body, female):
    """``walk(style="tiptoe")``: heels up through every stance, shorter steps, softer knees (its
    straightest tenth), feet planted (skate, FP); the ordinary walk at the same pace (heels down,
    long strides, knees straight at heel strike) fails each check."""
    from pipeline.errors import MotionError
    from pipeline.metrics.physical import foot_penetration, foot_thresholds, skate_speeds
    from pipeline.motion.generators import standing_state
    from pipeline.motion.locomotion import walk

    for walker in (body, female):
        thresholds = foot_thresholds(walker)
        heels = [walker.marker_names.index(name) for name in ("LHEE", "RHEE")]
        figures = {}
        for style in ("walk", "tiptoe"):
            motion = walk(walker, standing_state(walker, np.zeros(2), 0.0), np.array([[0.0, -3.0], [1.0, -4.0]]), 30.0,
                          np.random.default_rng(0), pace=0.5, style=style)
            markers = motion.markers(walker)
            quarter = slice(motion.frames // 4, motion.frames - motion.frames // 4)
            lift = markers[quarter][:, heels, 2] - thresholds[[3, 0]]
            _, hips, knees, ankles = _legs(walker, motion)
            pelvis = hips.mean(axis=1)
            figures[style] = {"heels_cm": 100 * float(np.median(lift)), "heels_low": float(np.mean(lift < 0.02)),
                              "stride_m": gait_figures(pelvis, hips, knees, ankles, motion.fps)["stride_m"],
                              "knee_deg": float(np.percentile(knee_flexion(hips, knees, ankles)[quarter], 10)),
                              "skate_p99": float(np.percentile(skate_speeds(markers, thresholds, motion.fps), 99)),
                              "FP": foot_penetration(markers, thresholds)}
        tiptoe, plain = figures["tiptoe"], figures["walk"]
        assert tiptoe["heels_cm"] >= 6.0 and tiptoe["heels_low"] == 0.0, figures
        assert plain["heels_cm"] < 2.0, figures
        assert tiptoe["stride_m"] <= 0.7 * plain["stride_m"], figures
        assert tiptoe["knee_deg"] >= plain["knee_deg"] + 8.0, figures
        assert tiptoe["skate_p99"] <= 2.0 and tiptoe["FP"] <= 0.005, figures
    with pytest.raises(MotionError, match="tiptoe"):
        walk(body, standing_state(body, np.zeros(2), 0.0), np.array([[0.0, -1.0]]), 30.0, np.random.default_rng(0),
             style="hop")


def _turn_figures(body, world):
    from pipeline.body.skinning import skin
    from pipeline.metrics.gait import turn_figures
    from pipeline.metrics.physical import foot_thresholds

    hips = np.stack([world[:, body.joint_index(f"{side}UpLeg"), :3, 3] for side in ("Left", "Right")], axis=1)
    return turn_figures(skin(body, world, "markers"), foot_thresholds(body), hips, 30.0)


@pytest.fixture(scope="module")
def turning_shot(built_shots, tmp_path_factory):
    """A built shot whose walks start and end with turns (living room, through every module)."""
    from pipeline.cli import main
    from pipeline.metrics import fidelity
    from tests.conftest import copy_shot

    shot = copy_shot(built_shots("living_room"), tmp_path_factory.mktemp("turns"))
    plot = "Jack walks to the window. Then he walks to the door. Then he walks back to the window."
    assert main(["new", str(shot), "--force", "--scene", "living_room", "--plot", plot, "--cast", "Jack:male"]) == 0
    assert main(["build", str(shot)]) == 0
    return fidelity.read_shot(shot)


def test_turns_step_round_instead_of_spinning_on_planted_feet(turning_shot, body):
    """Turning on the spot and at the start and end of walks, people step round: on a built shot the
    pelvis never faces more than TURN_TARGETS' hip rotation away from a planted foot nor turns while
    both feet stay planted, through turns of 90 deg and more. The broken input: the old spin (one
    short standing turn, the pelvis turning on its own over the planted feet) fails."""
    from pipeline.metrics.gait import TURN_TARGETS, misses
    from pipeline.motion import locomotion
    from pipeline.motion.generators import standing_state

    world = turning_shot.world["Jack"]
    figures = _turn_figures(turning_shot.bodies["Jack"], world)
    assert misses({k: figures[k] for k in TURN_TARGETS}) == [], figures
    hips = world[:, 0, :3, :3] @ np.linalg.inv(turning_shot.bodies["Jack"].bind_transforms[0, :3, :3])
    heading = np.unwrap(np.arctan2(*(hips @ [0.0, -1.0, 0.0])[:, :2].T[::-1]))
    steps = [heading[k + 60] - heading[k] for k in range(0, len(heading) - 60, 10)]
    assert np.degrees(np.max(np.abs(steps))) >= 90.0, "no turn of 90 deg within 2 s to measure"
    # On the spot, 180 deg: steps round ...
    motion = locomotion.walk(body, standing_state(body, np.zeros(2), 0.0), np.zeros((1, 2)), 30.0,
                             np.random.default_rng(0), speed_mps=1.2, final_yaw=np.pi)
    assert misses({k: _turn_figures(body, motion.world(body))[k] for k in TURN_TARGETS}) == []
    # ... where the old spin turned the pelvis over a planted foot (faster than its feet stepped:
    # 180 deg in 1.05 s, a step every 0.5 s).
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(locomotion, "between_feet", lambda yaw, *args: yaw)
        patch.setattr(locomotion, "_turn_duration", lambda angle: 0.15 + 0.9 * abs(float(angle)) / np.pi)
        patch.setattr(locomotion, "TURN_STEP_S", 0.5)
        spin = locomotion.walk(body, standing_state(body, np.zeros(2), 0.0), np.zeros((1, 2)), 30.0,
                               np.random.default_rng(0), speed_mps=1.2, final_yaw=np.pi)
    assert _turn_figures(body, spin.world(body))["hip_rotation_deg"] > TURN_TARGETS["hip_rotation_deg"]
