"""Two people told to sit on one seat: side by side on a sofa, another chair when it is a chair."""
import numpy as np
import pytest

from pipeline.errors import MotionError
from pipeline.motion.module import _seated_hips, _shared_seat
from pipeline.motion.types import Motion, Seated, State
from pipeline.scene.grid import ObjectInfo
from pipeline.scene.seat_sharing import HALF_PLACE_M, HIPS_APART_M, PLACES_PER_M, free_part, sittable_span, split_part


class _Open:
    """An SDF with nothing near: every point is 1 m from geometry."""

    def query(self, points):
        return np.ones(len(points))


class _Armrests:
    """An SDF of two armrests: the planes x = low and x = high, solid outside them."""

    def __init__(self, low, high):
        self.low, self.high = low, high

    def query(self, points):
        return np.minimum(points[:, 0] - self.low, self.high - points[:, 0])


def _seat(name, x0, x1, y0=0.0, y1=0.6, label="sofa"):
    """A seat facing -y whose top spans x0..x1, y0..y1 at 0.45 m."""
    surface = np.array([[x0, y0, 0.45], [x1, y0, 0.45], [x1, y1, 0.45], [x0, y1, 0.45]])
    return ObjectInfo(name, label, f"/Shot/Scene/{name}", np.array([[x0, y0, 0.0], [x1, y1, 0.9]]),
                      {"kinds": ["sit"], "seat_height_m": 0.45, "surface": surface, "facing": np.array([0.0, -1.0, 0.0])})


def _across(info):
    return np.asarray(info.affordance["surface"])[:, 0]


def test_the_second_person_on_a_sofa_sits_beside_the_first():
    sofa = _seat("Sofa", -1.0, 1.0)
    part = free_part(sofa, [np.array([0.0, 0.35])], _Open())
    x = _across(part)
    assert np.ptp(x) == pytest.approx(2 * HALF_PLACE_M)
    assert abs(x.mean()) >= HIPS_APART_M and -1.0 <= x.min() and x.max() <= 1.0
    # Both ends taken: the middle is left.
    middle = free_part(sofa, [np.array([-0.75, 0.3]), np.array([0.75, 0.3])], _Open())
    assert abs(_across(middle).mean()) <= 1.0 / PLACES_PER_M  # the middle, to a place step
    # A seat for one is full once somebody sits on it.
    assert free_part(_seat("Chair", 0.0, 0.5, label="chair"), [np.array([0.25, 0.3])], _Open()) is None
    # The seat's depth and height are kept.
    assert np.ptp(np.asarray(part.affordance["surface"])[:, 1]) == pytest.approx(0.6)
    assert np.allclose(np.asarray(part.affordance["surface"])[:, 2], 0.45)


class _Scene:
    def __init__(self, objects):
        self.objects, self.sdf = objects, _Open()


def _clip(frames, seated_on=None, xy=(0.0, 0.0)):
    state = State(np.zeros((1, 4)), np.array([*xy, 0.5]), np.array([0.0, -1.0]), None,
                  Seated("sit", seated_on, np.zeros(2), np.array([0.0, -1.0]), np.zeros((2, 3)),
                         np.zeros((1, 1, 4), np.float32), np.zeros((1, 3), np.float32)) if seated_on else None)
    return Motion(30.0, np.zeros((frames, 3)), np.tile([1.0, 0, 0, 0], (frames, 1, 1)), end_state=state)


def _task(target):
    from pipeline.motion.generators import Task
    from pipeline.plot.orders import Order

    return Task(Order("sit", "chair"), 2, "Amy", target, 30.0)


def test_seated_hips_follow_who_sits_when():
    jack = [_clip(40), _clip(60, "/Shot/Scene/Chair_1", (1.0, 2.0)), _clip(30)]
    assert [list(h) for h in _seated_hips({"Jack": jack}, "/Shot/Scene/Chair_1", 100)] == [[1.0, 2.0]]
    assert _seated_hips({"Jack": jack}, "/Shot/Scene/Chair_1", 131) == []  # he is up and gone by then
    assert _seated_hips({"Jack": jack}, "/Shot/Scene/Chair_2", 0) == []


def test_a_taken_chair_sends_the_next_person_to_the_nearest_free_one():
    chairs = [_seat(f"Chair_{k}", x, x + 0.45, label="chair") for k, x in ((1, 0.0), (2, 3.0), (3, 1.0))]
    scene = _Scene(chairs)
    jack = {"Jack": [_clip(40), _clip(60, "/Shot/Scene/Chair_1", (0.22, 0.3))]}
    task, repair = _shared_seat(_task(chairs[0]), scene, np.array([0.0, -1.0]), jack, 50)
    assert task.target.name == "Chair_3" and "Chair_1 is taken" in repair["repair"]
    # Nobody on it: the task is left as it is.
    same, none = _shared_seat(_task(chairs[1]), scene, np.array([0.0, -1.0]), jack, 50)
    assert same.target is chairs[1] and none is None
    # Every chair taken: one line saying so.
    everyone = {name: [_clip(60, chair.prim_path, (0.22, 0.3))] for name, chair in zip("ABC", chairs)}
    with pytest.raises(MotionError) as error:
        _shared_seat(_task(chairs[0]), scene, np.array([0.0, -1.0]), everyone, 10)
    assert "\n" not in str(error.value) and "Chair_1 is taken" in str(error.value)


def test_the_only_chair_taken_sends_the_next_person_to_the_nearest_other_seat_not_a_bed():
    """Fresh corpus 415:0: 'Amy sits down on the chair. ... Jack sits on the chair.' in a flat with one
    chair exited 2 ('no other chair is free'); he sits on the nearest other seat, said in a repair."""
    chair = _seat("Chair1", 0.0, 0.45, label="chair")
    bed = _seat("Bed", 0.6, 2.0, label="bed")
    bed.affordance["kinds"] = ["lie", "sit"]
    sofa, far_sofa = _seat("Sofa", 2.5, 4.5), _seat("Sofa_2", 6.0, 8.0)
    scene = _Scene([chair, bed, far_sofa, sofa])
    amy = {"Amy": [_clip(60, "/Shot/Scene/Chair1", (0.22, 0.3))]}
    task, repair = _shared_seat(_task(chair), scene, np.array([0.0, -1.0]), amy, 10)
    assert task.target.name == "Sofa" and "no other chair is free" in repair["repair"]


def test_a_sofa_two_characters_sit_on_is_split_between_them():
    from pipeline.motion.module import _share_seats
    from pipeline.motion.generators import Task
    from pipeline.plot.orders import Order

    sofa, chair = _seat("Sofa", -1.0, 1.0), _seat("Chair", 2.0, 2.45, label="chair")
    tasks = {"Jack": [Task(Order("walk", "sofa"), 0, "Jack", sofa, 30.0), Task(Order("sit", "sofa"), 1, "Jack", sofa, 30.0)],
             "Amy": [Task(Order("start", "sofa", pose="sit"), 0, "Amy", sofa, 30.0),
                     Task(Order("sit", "chair"), 1, "Amy", chair, 30.0)]}
    shared = _share_seats(tasks, _Open())
    jack, amy = _across(shared["Jack"][1].target), _across(shared["Amy"][0].target)
    assert (jack.min(), jack.max()) == pytest.approx((-1.0, 0.0)) and (amy.min(), amy.max()) == pytest.approx((0.0, 1.0))
    assert shared["Jack"][0].target is sofa and shared["Amy"][1].target is chair  # walks and lone seats untouched
    # A chair is too narrow to split: who sits when decides (see above).
    both = {"Jack": [Task(Order("sit", "chair"), 0, "Jack", chair, 30.0)], "Amy": [Task(Order("sit", "chair"), 0, "Amy", chair, 30.0)]}
    assert all(t[0].target is chair for t in _share_seats(both, _Open()).values())


def test_armrests_narrow_the_seat_the_parts_divide():
    # The cushion's polygon spans -1..1 but armrests stand at -0.8 and 0.7 at hip height.
    sofa = _seat("Sofa", -1.0, 1.0)
    low, high = sittable_span(sofa, _Armrests(-0.8, 0.7))
    assert low == pytest.approx(-0.8, abs=0.04) and high == pytest.approx(0.7, abs=0.04)
    assert sittable_span(sofa, _Open()) == (-1.0, 1.0)
    right = _across(split_part(sofa, 1, 2, _Armrests(-0.8, 0.7)))
    assert right.max() == pytest.approx(0.7, abs=0.04) and right.min() == pytest.approx(-0.05, abs=0.04)
    # One sitter gets the stretch between the armrests (bolsters), not the cushion under them.
    alone = _across(split_part(sofa, 0, 1, _Armrests(-0.8, 0.7)))
    assert alone.min() == pytest.approx(-0.8, abs=0.04) and alone.max() == pytest.approx(0.7, abs=0.04)
    assert split_part(sofa, 0, 1, _Open()) is sofa


class _TableOver:
    """An SDF of a table top over the seat: solid between 0.71 and 0.75 m, wherever x and y are."""

    def query(self, points):
        return np.maximum(0.71 - points[:, 2], points[:, 2] - 0.75)


def test_a_table_over_a_bench_is_not_an_end_of_it():
    # A 1.4 m bench tucked under a dining table: the probe at seat + 0.25 m meets the table top over
    # the middle. That is something above the seat, not an armrest: two people still fit on it.
    bench = _seat("Bench", -0.7, 0.7, label="bench")
    assert sittable_span(bench, _TableOver()) == pytest.approx((-0.7, 0.7))
    assert free_part(bench, [np.array([-0.3, 0.3])], _TableOver()) is not None
    # Armrests are still found.
    assert sittable_span(bench, _Armrests(-0.5, 0.6)) == pytest.approx((-0.48, 0.58), abs=0.011)
