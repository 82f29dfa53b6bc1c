"""A walk whose next order sits or lies on the object walked to ("Jack sits on the sofa": walk +
sit) is one path onto the sit's stand spot, turned while stepping; the sit then sits down at once.
On the preset grids, through the motion module's chain."""
import numpy as np
import pytest

from bench.scenarios.presets import preset_grid, rng_factory
from pipeline.body.model import build_body
from pipeline.motion.locomotion import walk
from pipeline.motion.module import animate_cast
from pipeline.motion.generators import standing_state
from pipeline.motion.pose import yaw_of
from pipeline.plot.orders import Order

FPS = 30.0


@pytest.fixture(scope="module")
def bodies():
    return {"Jack": build_body(0.0, 0), "Lena": build_body(1.0, 2)}


def _path_m(xy, step=10):
    samples = np.vstack([xy[::step], xy[-1:]])
    return float(np.linalg.norm(np.diff(samples, axis=0), axis=1).sum())


def _walk_then(grid, body, name, label, kind, start):
    seat = grid.object(label)
    orders = {name: [(Order("walk", label.lower()), seat), (Order(kind, label.lower()), seat)]}
    motion, frames = animate_cast(orders, {name: body}, grid, FPS, rng_factory, {name: start})[name]
    return motion, frames


@pytest.mark.parametrize("preset, label, kind, start", [
    ("living_room", "Sofa", "sit", ((-2.18, -1.69), 0.0)),   # the demo's Jack, from the room's SW
    ("living_room", "Sofa", "sit", ((2.0, 0.2), np.pi)),     # from the side of the tv
    ("bedroom", "Bed", "sit", ((-1.73, 1.42), 0.0)),         # probe s05's Lena, from beside the bed's head
    ("bedroom", "Bed", "lie", ((1.0, -1.2), 0.5)),
])
def test_a_walk_then_a_sit_is_one_path_ending_on_the_stand_spot(bodies, preset, label, kind, start):
    """The walk ends where the sit sits down from (the seated state's stand spot) with the back to the
    seat; the sit order walks no more (no locomotion segment, the pelvis moves < 3 cm sideways before
    it goes down) and is seated within 1 s; the whole way is at most 1 m longer than straight.
    Before: the walk ended at the seat's near spots (the demo: its left end, 0.9 m off) and the sit
    walked again, turned 145 deg standing and sat 5.8 s after the walk's end (s05's bed: +2.05 m)."""
    grid = preset_grid(preset)
    body = bodies["Lena" if preset == "bedroom" else "Jack"]
    motion, frames = _walk_then(grid, body, "X", label, kind, (np.array(start[0]), start[1]))
    (w0, w1), (s0, s1) = frames
    seated = motion.end_state.seated
    root = motion.root_translation.astype(np.float64)
    assert np.linalg.norm(root[w1 - 1, :2] - seated.stand_xy) <= 0.02
    sit = [s for s in motion.segments if s.start >= s0 and s.end <= s1]
    assert [s.generator for s in sit] == ["seat"]
    hips_z = root[s0:s1, 2]
    down = s0 + int(np.argmax(hips_z < hips_z[0] - 0.1))
    assert np.linalg.norm(root[s0:down, :2] - root[s0, :2], axis=1).max() < 0.03 + np.linalg.norm(
        root[down, :2] - root[s0, :2])
    assert (down - s0) / FPS < 1.0
    straight = float(np.linalg.norm(root[down, :2] - root[0, :2]))
    assert _path_m(root[:down + 1, :2]) - straight <= 1.0
    # Turned to sit when the walk ends: the hips' right-to-left line is the seat's facing turned
    # +90 deg (within 10 deg).
    facing = np.asarray(seated.facing, dtype=np.float64)
    assert _hips_across(body, motion)[w1 - 1] @ np.array([-facing[1], facing[0]]) > np.cos(np.radians(10))


def _hips_across(body, motion):
    """Return the unit line from the right hip joint to the left one per frame, (T, 2)."""
    world = motion.world(body)
    line = world[:, body.joint_index("LeftUpLeg"), :2, 3] - world[:, body.joint_index("RightUpLeg"), :2, 3]
    return line / np.linalg.norm(line, axis=1, keepdims=True)


def test_backing_onto_a_seat_turns_while_stepping(bodies):
    """turn_walking: a walk that must end turned 180 deg from its way in turns over its last steps,
    not standing after it stops: its hips are turned to within 15 deg of the end at least 0.5 s sooner
    than the same walk turning on the spot (1 s before standing turns stepped every 0.3 s, not 0.5 s:
    on the spot now takes 0.7 s longer), it ends sooner, and both end facing the final yaw."""
    body = bodies["Jack"]
    start = standing_state(body, np.array([0.0, -1.0]), float(yaw_of(np.array([0.0, 1.0]))))
    path = np.array([[0.0, -1.0], [0.0, 1.2]])
    final = float(yaw_of(np.array([0.0, -1.0])))
    clips = [walk(body, start, path, FPS, np.random.default_rng(4), final_yaw=final, turn_walking=turning)
             for turning in (False, True)]
    turned = []
    for clip in clips:
        across = _hips_across(body, clip)
        turned.append(int(np.flatnonzero(across @ across[-1] < np.cos(np.radians(15)))[-1]) + 1)
        assert abs(np.angle(np.exp(1j * (yaw_of(clip.end_state.facing) - final)))) < np.radians(5)
    assert turned[1] <= turned[0] - 0.5 * FPS
    assert clips[1].frames < clips[0].frames
    assert np.linalg.norm(clips[1].end_state.xy - path[-1]) < 0.03
