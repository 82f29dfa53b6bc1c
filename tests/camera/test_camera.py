"""Camera module: coverage of the paper shot (clearance, framing, cut lengths, 180° rule,
edit list, determinism, user overrides) and small unit checks of the edit and the lens."""
from __future__ import annotations

import numpy as np
import pytest
from pxr import Gf, Sdf, Usd, UsdGeom

from pipeline.camera import clearance
from pipeline.camera.edit import MIN_SHOT_SECONDS, interactions, plan_edit
from pipeline.camera.layer import CAMERAS_PATH, LIVE_CAMERA_ATTR, TRACKS_LAYER
from pipeline.camera.lens import look_frames, xform_euler
from pipeline.camera import placement
from pipeline.camera.edit import Framing
from pipeline.camera.placement import KEY_STEP, action_line, side_of_line, track_subjects
from pipeline.camera.subjects import Subject
from pipeline.camera.subjects import read_subjects
from pipeline.cli import main
from pipeline.memo import Memo
from pipeline.usdio.skel import read_bodies
from pipeline.plot.module import read_orders
from pipeline.render.sensor import camera_view, live_camera_path
from pipeline.scene.load import load_scene_grid
from tests.conftest import copy_shot

#: Normalised image extent the subjects' points must stay within (the edge is ±1).
IN_FRAME = 0.97


class Shot:
    """The built paper shot read back: stage, subjects, SDF, orders and cameras."""

    def __init__(self, path):
        self.path = path
        self.stage = Usd.Stage.Open(str(path))
        self.frames = int(self.stage.GetEndTimeCode()) + 1
        self.fps = self.stage.GetTimeCodesPerSecond()
        self.characters = read_orders(self.stage)["characters"]
        self.subjects = read_subjects(self.stage, read_bodies(self.stage), self.frames)
        self.sdf = load_scene_grid(self.stage).sdf
        self.cameras = [p for p in self.stage.GetPrimAtPath(CAMERAS_PATH).GetChildren() if p.IsA(UsdGeom.Camera)]
        self.live = [live_camera_path(self.stage, Usd.TimeCode(f)) for f in range(self.frames)]

    def eye(self, camera: str, frame: int) -> np.ndarray:
        return camera_view(self.stage.GetPrimAtPath(camera), Usd.TimeCode(frame)).to_world[:3, 3]

    def subjects_of(self, camera: str) -> list[str]:
        names = list(self.stage.GetPrimAtPath(camera).GetAttribute("crafter:subjects").Get())
        return names or list(self.subjects)


@pytest.fixture(scope="module")
def shot(paper_shot):
    return Shot(paper_shot)


def test_cameras_clear_of_furniture_and_walls_at_every_frame(shot):
    assert {p.GetName() for p in shot.cameras} >= {"Wide", "Single_Jack", "Single_Amy", "TwoShot_Jack_Amy"}
    for prim in shot.cameras:
        cache = [UsdGeom.Xformable(prim).ComputeLocalToWorldTransform(Usd.TimeCode(f)) for f in range(shot.frames)]
        eyes = np.array([m.ExtractTranslation() for m in cache])
        space = clearance.free_space(shot.sdf, eyes)
        assert space.min() > clearance.CLEARANCE_M - 0.01, (prim.GetName(), int(space.argmin()), space.min())


def test_every_camera_has_a_positive_focal_length_at_every_frame(shot):
    from pipeline.check import check_cameras

    for prim in shot.cameras:
        focal = prim.GetAttribute("focalLength")
        values = np.array([focal.Get(t) for t in focal.GetTimeSamples()])
        assert values.min() >= placement.SHORTEST_FOCAL_MM, (prim.GetName(), int(values.argmin()))
    assert check_cameras(shot.stage) == []


def test_someone_beside_the_lens_leaves_the_frame_instead_of_zeroing_the_focal_length():
    eyes = np.zeros((3, 3))
    targets = np.tile([4.0, 0.0, 0.0], (3, 1))
    ahead = [[3.0, 0.3, 0.0], [3.0, -0.3, 0.2]]
    # Frame 1 has a third point level with the lens, 0.5 m to its side; the others only points ahead.
    points = np.array([ahead + [[3.0, 0.0, 0.0]], ahead + [[0.0, 0.5, 0.0]], ahead + [[3.0, 0.0, 0.0]]])
    focal = placement._fit_focal(eyes, targets, points, placement.LONGEST_FOCAL_MM["single"], 1.0)
    assert (focal >= placement.SHORTEST_FOCAL_MM).all() and (focal <= placement.LONGEST_FOCAL_MM["single"]).all()
    assert focal[1] > 30.0, focal  # fitted to the points ahead, not opened wide for the one at the side


def test_check_names_a_camera_whose_focal_length_is_zero_at_some_frame():
    from pipeline.check import check_cameras

    stage = Usd.Stage.CreateInMemory()
    camera = UsdGeom.Camera.Define(stage, "/Shot/Cameras/Wide")
    for frame, value in enumerate([18.0, 0.0, 0.0, 18.0]):
        camera.GetFocalLengthAttr().Set(value, frame)
    lines = check_cameras(stage)
    assert len(lines) == 1 and "/Shot/Cameras/Wide" in lines[0] and "2 frame(s), the first 1" in lines[0]
    camera.GetFocalLengthAttr().Set(18.0, 1)
    camera.GetFocalLengthAttr().Set(18.0, 2)
    assert check_cameras(stage) == []


def test_live_camera_frames_its_subjects_and_sees_their_heads(shot):
    """Every subject the live camera frames (in sight, or about to enter) is inside the frame."""
    from pipeline.camera.subjects import framed_frames

    for frame, camera in enumerate(shot.live):
        view = camera_view(shot.stage.GetPrimAtPath(camera), Usd.TimeCode(frame))
        local = np.linalg.inv(view.to_world)
        subjects = tuple(shot.subjects_of(camera))
        framed = framed_frames(shot.subjects, subjects, shot.fps)[:, frame]
        names = [name for name, seen in zip(subjects, framed) if seen]
        points = np.concatenate([shot.subjects[n].points[frame] for n in names])
        camera_space = points @ local[:3, :3].T + local[:3, 3]
        depth = -camera_space[:, 2]
        assert depth.min() > 0.2, (frame, camera)
        half_x = np.tan(np.radians(view.fov_x_deg) / 2)
        u = camera_space[:, 0] / depth / half_x
        v = camera_space[:, 1] / depth / (half_x * 9 / 16)
        assert np.abs(u).max() < IN_FRAME and np.abs(v).max() < IN_FRAME, (frame, camera, u, v)
        # A head can be seen only when its character is in sight (one waiting beyond the door is not).
        heads = np.array([shot.subjects[n].head[frame] for n in names if shot.subjects[n].visible[frame]])
        sight = clearance.sight_clearance(shot.sdf, np.repeat(view.to_world[None, :3, 3], len(heads), 0), heads)
        assert sight.min() > 0.0, (frame, camera, sight)


def test_no_shot_shorter_than_two_seconds(shot):
    attribute = shot.stage.GetPrimAtPath(CAMERAS_PATH).GetAttribute(LIVE_CAMERA_ATTR)
    cuts = list(attribute.GetTimeSamples())
    assert cuts[0] == 0 and len(cuts) >= 2
    lengths = np.diff(cuts + [shot.frames])
    assert lengths.min() >= MIN_SHOT_SECONDS * shot.fps, lengths


def test_edit_list_names_existing_cameras(shot):
    attribute = shot.stage.GetPrimAtPath(CAMERAS_PATH).GetAttribute(LIVE_CAMERA_ATTR)
    for time in attribute.GetTimeSamples():
        name = attribute.Get(time)
        assert shot.stage.GetPrimAtPath(CAMERAS_PATH.AppendChild(name)).IsA(UsdGeom.Camera), name
    assert len(set(shot.live)) >= 2


def test_cuts_around_an_interaction_keep_the_180_degree_rule(shot):
    windows = interactions(shot.characters)
    assert windows
    margin = round(2 * shot.fps)
    checked = 0
    for window in windows:
        origin, direction = action_line(shot.subjects, window)
        # The pair's two-shot may open before the interaction (an entrance): its cut counts too.
        begin = window.start
        while begin > 0 and shot.live[begin - 1] == shot.live[window.start] and "TwoShot" in shot.live[begin]:
            begin -= 1
        for frame in range(max(1, begin - margin + 1), min(shot.frames, window.end + margin + 1)):
            before, after = shot.live[frame - 1], shot.live[frame]
            if before == after:
                continue
            sides = [side_of_line(origin[frame], direction, shot.eye(before, frame - 1)),
                     side_of_line(origin[frame], direction, shot.eye(after, frame))]
            assert sides[0] * sides[1] > 0, (window, frame, before, after, sides)
            checked += 1
    assert checked, "no cut near an interaction to check"


def test_module_is_deterministic(shot, tmp_path):
    copy = copy_shot(shot.path, tmp_path)
    assert main(["build", str(copy), "--only", "camera", "--force"]) == 0
    for relative in ("camera.usda", TRACKS_LAYER):
        original = shot.path.with_name("shot.layers") / relative
        assert (copy.with_name("shot.layers") / relative).read_bytes() == original.read_bytes(), relative


def _moved_from(subject: Subject, frame: int, offset) -> Subject:
    """Return ``subject`` shifted by ``offset`` (3,) metres from ``frame`` on."""
    shift = np.zeros_like(subject.head)
    shift[frame:] = offset
    return Subject(subject.name, subject.points + shift[:, None], subject.head + shift,
                   subject.pelvis + shift, subject.facing, subject.visible)


def _same_track(a, b) -> bool:
    return all(np.array_equal(x, y) for x, y in ((a.eyes, b.eyes), (a.targets, b.targets), (a.focal_mm, b.focal_mm)))


def test_an_edit_recomputes_only_the_keyframes_whose_inputs_changed(shot, tmp_path, monkeypatch):
    """Jack's single after Amy moves from frame ``moved`` on and a side is wanted over [40, 60]:
    the keyframes from ``moved`` and those in the side's frames are recomputed, the rest read back,
    and the track equals one solved from nothing. A key that leaves out the other characters
    (deliberately wrong) reuses stale costs, and the comparison catches it."""
    framing = Framing("single", ("Jack",))
    frames = len(shot.subjects["Jack"].head)
    moved = (frames // 2) // KEY_STEP * KEY_STEP + 1  # just after a keyframe
    edited = dict(shot.subjects, Amy=_moved_from(shot.subjects["Amy"], moved, (0.6, -0.4, 0.0)))
    origin = np.zeros((frames, 2))
    wanted = np.zeros(frames, dtype=np.int64)
    wanted[40:61] = 1
    sides = [(origin, np.array([1.0, 0.0]), wanted)]
    keys = placement._keyframes(frames)
    first = Memo(tmp_path, "salt")
    track_subjects(framing, shot.subjects, shot.sdf, shot.fps, [], first)
    first.save()
    again = Memo(tmp_path, "salt")
    reused = track_subjects(framing, edited, shot.sdf, shot.fps, sides, again)
    assert again.misses == int(((keys >= moved) | ((keys >= 40) & (keys <= 60))).sum())
    assert again.hits == len(keys) - again.misses
    fresh = track_subjects(framing, edited, shot.sdf, shot.fps, sides)
    assert _same_track(reused, fresh)

    # The solve really depends on Amy: a key blind to her reads Jack's old costs back, and differs.
    real = placement._subjects_at
    monkeypatch.setattr(placement, "_subjects_at", lambda subjects, frame: real({"Jack": subjects["Jack"]}, frame))
    blind = Memo(tmp_path / "blind", "salt")
    track_subjects(framing, shot.subjects, shot.sdf, shot.fps, [], blind)
    blind.save()
    stale = track_subjects(framing, edited, shot.sdf, shot.fps, [], Memo(tmp_path / "blind", "salt"))
    assert not _same_track(stale, track_subjects(framing, edited, shot.sdf, shot.fps, []))


def test_user_override_of_the_edit_list_wins(shot, tmp_path):
    copy = copy_shot(shot.path, tmp_path)
    layer = Sdf.Layer.FindOrOpen(str(copy))
    cameras = Sdf.CreatePrimInLayer(layer, CAMERAS_PATH)
    spec = Sdf.AttributeSpec(cameras, LIVE_CAMERA_ATTR, Sdf.ValueTypeNames.String)
    layer.SetTimeSample(spec.path, 0.0, "Single_Amy")
    layer.SetTimeSample(spec.path, 200.0, "Wide")
    layer.Save()
    assert main(["build", str(copy)]) == 0
    stage = Usd.Stage.Open(str(copy))
    assert live_camera_path(stage, Usd.TimeCode(450)) == "/Shot/Cameras/Wide"
    assert live_camera_path(stage, Usd.TimeCode(120)) == "/Shot/Cameras/Single_Amy"


def test_xform_euler_matches_look_at():
    eyes = np.array([[0.0, 0.0, 1.5], [1.0, 2.0, 1.2], [-2.0, 1.0, 1.8]])
    targets = np.array([[1.0, 2.0, 1.0], [-1.0, 0.5, 2.0], [-2.5, -3.0, 0.4]])
    axes = look_frames(eyes, targets)
    stage = Usd.Stage.CreateInMemory()
    camera = UsdGeom.Xformable(UsdGeom.Camera.Define(stage, "/Camera"))
    translate, rotate = camera.AddTranslateOp(), camera.AddRotateXYZOp()
    for eye, axis, angles in zip(eyes, axes, xform_euler(axes)):
        translate.Set(Gf.Vec3d(*eye))
        rotate.Set(Gf.Vec3f(*angles))
        matrix = np.array(camera.ComputeLocalToWorldTransform(Usd.TimeCode.Default())).T
        assert np.allclose(-matrix[:3, 2], axis[2], atol=1e-5) and np.allclose(matrix[:3, 1], axis[1], atol=1e-5)


def _row(kind, start, end, partner=None):
    return {"kind": kind, "partner": partner, "startFrame": start, "endFrame": end}


def test_edit_merges_short_beats_and_follows_who_acts():
    characters = {"A": [_row("walk", 0, 70), _row("sit", 71, 90), _row("interact", 91, 200, "B")],
                  "B": [_row("walk", 0, 100), _row("interact", 101, 200, "A")]}
    shots = plan_edit(characters, 201, 30.0)
    # A's one-second sit is too short for a cut: the wide runs on until the hug.
    assert [(s.framing.name, s.start, s.end) for s in shots] == [("Wide", 0, 100), ("TwoShot_A_B", 101, 200)]
    characters["A"][1] = _row("sit", 71, 160)
    characters["A"][2] = _row("interact", 161, 200, "B")
    characters["B"][0] = _row("walk", 0, 160)
    characters["B"][1] = _row("interact", 161, 200, "A")
    # A sits alone for three seconds, then a hug too short for its own shot: the
    # two-shot takes over A's single.
    assert [(s.framing.name, s.start, s.end) for s in plan_edit(characters, 201, 30.0)] == [
        ("Wide", 0, 70), ("TwoShot_A_B", 71, 200)]
    characters["A"][2] = _row("interact", 161, 260, "B")
    characters["B"][1] = _row("interact", 161, 260, "A")
    assert [(s.framing.name, s.start, s.end) for s in plan_edit(characters, 261, 30.0)] == [
        ("Wide", 0, 70), ("Single_A", 71, 160), ("TwoShot_A_B", 161, 260)]


def test_the_edit_does_not_cut_to_one_waiting_out_of_sight():
    """B's entrance order starts at frame 15 but B is out of sight (beyond the door) until 220: the
    shot opens on the wide while A walks, not on B's single framing an empty doorway; A sits, and
    the cut to B comes when B comes into sight."""
    characters = {"A": [_row("walk", 0, 150), _row("sit", 151, 400)],
                  "B": [_row("start", 0, 14), _row("walk", 15, 400)]}
    visible = {"A": np.ones(401, bool), "B": np.arange(401) >= 220}
    assert plan_edit(characters, 401, 30.0)[0].framing.name == "Single_B"  # without sight: B's single
    shots = plan_edit(characters, 401, 30.0, visible)
    assert [(s.framing.name, s.start, s.end) for s in shots] == [("Wide", 0, 150), ("Single_A", 151, 219),
                                                                 ("Single_B", 220, 400)]


def test_a_short_opening_before_an_entrance_stays_on_the_wide():
    """'Nora is sitting at a table, reading a book. Ben comes in, waves at her ...' (lead's review, main
    247f5f9): Nora reads from 36, Ben comes into sight at 41; the opening wide (0-40) was too short and the
    entrance's shot took it over, so frame 0 was Ben's single, framing the empty doorway he was behind."""
    characters = {"A": [_row("start", 0, 35), _row("act", 36, 170), _row("interact", 171, 366, "B")],
                  "B": [_row("start", 0, 14), _row("interact", 15, 366, "A")]}
    visible = {"A": np.ones(400, bool), "B": np.arange(400) >= 41}
    shots = plan_edit(characters, 400, 30.0, visible)
    assert shots[0].framing.name == "Wide" and shots[0].start == 0  # was: Single_B over 0-170
    for shot in shots:
        assert all(visible[name][shot.start] for name in shot.framing.subjects), shot


def test_the_wide_frames_an_entrance_only_as_the_character_comes_in(shot):
    """Jack stands where his walk starts; Amy is beyond the door (where she first comes into sight)
    until frame 200: the wide frames Jack alone until a second before she appears, at the wide's
    own lens, then both."""
    from pipeline.camera.placement import ROLE_FOCAL_MM, track_wide
    from pipeline.camera.subjects import ENTRANCE_LEAD_S, framed_frames

    frames, fps = 301, 30.0
    def held(name, frame, visible):
        s = shot.subjects[name]
        hold = lambda array: np.repeat(array[frame:frame + 1], frames, axis=0)
        return Subject(name, hold(s.points), hold(s.head), hold(s.pelvis), hold(s.facing), visible)
    entrance = int(np.flatnonzero(shot.subjects["Amy"].visible)[0])
    subjects = {"Jack": held("Jack", 0, np.ones(frames, bool)),
                "Amy": held("Amy", entrance, np.arange(frames) >= 200)}
    framed = framed_frames(subjects, ("Jack", "Amy"), fps)
    lead = round(ENTRANCE_LEAD_S * fps)
    assert framed[0].all() and not framed[1, :200 - lead].any() and framed[1, 200 - lead:].all()
    box = lambda p: (p.min(axis=0), p.max(axis=0))
    points = placement.framing_points(subjects, ("Jack", "Amy"), framed)
    assert np.allclose(box(points[0]), box(subjects["Jack"].points[0]))
    assert np.allclose(box(points[250]), box(np.concatenate([subjects["Jack"].points[250],
                                                             subjects["Amy"].points[250]])))
    track = track_wide(subjects, shot.sdf, fps)
    from pipeline.camera.lens import fitting_focal, image_coordinates, look_frames, project

    def view(frame, names):
        points = np.concatenate([subjects[name].points[frame] for name in names])
        axes = look_frames(track.eyes[frame:frame + 1], track.targets[frame:frame + 1])
        return project(axes, track.eyes[frame:frame + 1], points[None])
    # Before she is framed, the lens is the one Jack alone needs (capped at the wide's own).
    jack_alone = min(ROLE_FOCAL_MM["wide"], float(fitting_focal(*view(100, ("Jack",)), placement.FRAME_MARGIN)[0]))
    assert abs(track.focal_mm[100] - jack_alone) < 0.05 * jack_alone, (track.focal_mm[100], jack_alone)
    # Once she is in, both are inside the frame.
    slopes, depth = view(250, ("Jack", "Amy"))
    assert depth.min() > 0.2 and np.abs(image_coordinates(slopes, track.focal_mm[250])).max() < 1.0


def test_an_entrance_keeps_its_cut_and_frames_whoever_acts_next_with_the_one_entering():
    """The paper shot's beat: A sits; B comes into sight at 340 and A gets up 59 frames later,
    before their hug at 459. B's entrance is seen: the two-shot from 340 (was A's single running
    on to 458, B walking in off screen); without the hug, the wide."""
    characters = {"A": [_row("walk", 0, 162), _row("sit", 163, 398), _row("stand", 399, 458),
                        _row("interact", 459, 643, "B")],
                  "B": [_row("start", 0, 14), _row("interact", 15, 643, "A")]}
    visible = {"A": np.ones(700, bool), "B": np.arange(700) >= 340}
    shots = plan_edit(characters, 700, 30.0, visible)
    assert [(s.framing.name, s.start, s.end) for s in shots] == [
        ("Wide", 0, 162), ("Single_A", 163, 339), ("TwoShot_A_B", 340, 699)]
    characters["A"][3] = _row("walk", 459, 643)
    characters["B"][1] = _row("walk", 15, 643)
    shots = plan_edit(characters, 700, 30.0, visible)
    assert [(s.framing.name, s.start, s.end) for s in shots] == [
        ("Wide", 0, 162), ("Single_A", 163, 339), ("Wide", 340, 699)]


def test_render_of_the_live_cameras_shows_the_characters(shot, tmp_path):
    from PIL import Image

    from pipeline.render.job import render_shot

    # A second into every shot of the edit.
    starts = list(shot.stage.GetPrimAtPath(CAMERAS_PATH).GetAttribute(LIVE_CAMERA_ATTR).GetTimeSamples())
    frames = [int(start) + 30 for start in starts]
    empty = tmp_path / "empty.usda"
    layer = Sdf.Layer.CreateNew(str(empty))
    layer.TransferContent(Sdf.Layer.FindOrOpen(str(shot.path)))
    layer.subLayerPaths = [str(shot.path.parent / p) for p in layer.subLayerPaths if not p.endswith("/cast.usda")]
    layer.Save()
    images = []
    for path in (shot.path, empty):
        summary = render_shot(path, frames=frames, res=(160, 90), spp=4, denoise=False,
                              out_dir=tmp_path / path.stem, movie=False)
        images.append([np.asarray(Image.open(p), dtype=np.float64)[..., :3] / 255 for p in summary["png"]])
    for frame, with_cast, without in zip(frames, *images):
        changed = np.abs(with_cast - without).mean(axis=-1) > 0.08
        assert changed.mean() > 0.02, (frame, changed.mean())


def test_a_pillar_beside_the_lens_is_foreground_and_one_behind_the_subject_is_not():
    from pipeline.camera.clearance import foreground_blocked
    from pipeline.scene.sdf import SdfGrid

    cell = 0.05
    axes = [np.arange(-1.0, 6.0 + cell / 2, cell), np.arange(-3.0, 3.0 + cell / 2, cell), np.arange(0.0, 2.5 + cell / 2, cell)]
    x, y, z = np.meshgrid(*axes, indexing="ij")

    def pillar_sdf(cx, cy):  # a vertical cylinder of radius 0.2 m, metres
        return SdfGrid(values=(np.hypot(x - cx, y - cy) - 0.2).astype(np.float32),
                       origin=np.array([-1.0, -3.0, 0.0]), cell=cell)

    eye, target = np.array([[0.0, 0.0, 1.4]]), np.array([[4.0, 0.0, 1.4]])
    half_width = np.array([0.5])  # a 36 mm back at 36 mm: 53 degrees across
    # Looking down +x, the frame's right is -y: a pillar 1.2 m ahead, 0.45 m to the right.
    near = foreground_blocked(pillar_sdf(1.2, -0.45), eye, target, half_width)
    assert near.tolist() == [[False, True]]
    assert foreground_blocked(pillar_sdf(1.2, 0.45), eye, target, half_width).tolist() == [[True, False]]
    # The same pillar behind the subjects' depth limit is background.
    assert not foreground_blocked(pillar_sdf(3.5, -1.3), eye, target, half_width).any()
