"""People clear of each other (issue 15, HHP): paths round people standing on them, walks that set off
together from an interaction not walking through each other, a walk over to someone not through her."""
import numpy as np
import pytest
from pxr import Usd

from bench.scenarios.presets import preset_grid, rng_factory
from pipeline.body.model import build_body
from pipeline.graph import build
from pipeline.modules import registry
from pipeline.motion.crowd import PASS_M, PERSON_CLEAR_M, departure_wait, without_people
from pipeline.motion.generators import PERSON_GAP_M, floor_path, grid_path
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order
from pipeline.scene.corpus import write_corpus_scene
from pipeline.scene.furniture import library_available
from pipeline.scene.load import load_scene_grid
from pipeline.shot import Shot, ShotParams, create_shot


@pytest.fixture(scope="module")
def grid():
    return preset_grid("living_room")


@pytest.fixture(scope="module")
def bodies():
    return {"Amy": build_body(1.0, 2), "Jack": build_body(0.0, 0)}


def _nearest(path, xy, step=0.02):
    """Least distance of a polyline (k, 2) to a point (2,), metres (sampled every ``step``)."""
    points = [p + t * (q - p) for p, q in zip(path[:-1], path[1:])
              for t in np.linspace(0, 1, max(2, int(np.linalg.norm(q - p) / step)))]
    return float(np.min(np.linalg.norm(np.asarray(points) - xy, axis=1)))


def test_a_path_goes_round_someone_standing_on_it(grid):
    start, goal, amy = np.array([-2.0, -1.2]), np.array([2.0, -1.2]), np.array([0.0, -1.2])
    assert _nearest(floor_path(grid, start, goal), amy) < 0.1  # the floor alone: straight through her
    path = grid_path(grid, start, goal, "Jack order 1 (walk)", around=(tuple(amy),))
    assert _nearest(path, amy) >= PERSON_CLEAR_M[0] - grid.walkable.cell
    assert np.allclose(path[0], start) and np.allclose(path[-1], goal)


def test_a_walk_away_from_someone_close_steps_away_first(grid):
    """After a hug (0.42 m apart) the walk to the far side of her first steps back, then goes round."""
    amy, start, goal = np.array([0.0, -1.2]), np.array([-0.42, -1.2]), np.array([2.0, -1.2])
    _, step_out = without_people(grid.walkable, [amy], start, goal)
    assert step_out is not None and np.linalg.norm(step_out - amy) >= PERSON_CLEAR_M[0]
    assert (step_out - amy) @ (start - amy) > 0  # straight away from her
    path = grid_path(grid, start, goal, "Jack order 2 (walk)", around=(tuple(amy),))
    assert _nearest(path, amy) >= np.linalg.norm(start - amy) - 0.01


def test_the_walk_whose_way_is_crossed_waits():
    fps = 30.0
    t = np.arange(90)[:, None] / fps
    jack = np.array([2.0, 0.0]) + t * np.array([0.0, 1.2])  # north through (2, 1.5)
    amy = np.array([0.5, 1.5]) + t * np.array([1.2, 0.0])  # east through (2, 1.5), at the same time
    wait = departure_wait(jack, (amy,), fps)
    assert wait > 0
    waited = np.vstack([np.repeat(jack[:1], wait, axis=0), jack])  # standing at his start meanwhile
    gaps = np.linalg.norm(waited - amy[np.minimum(np.arange(len(waited)), len(amy) - 1)], axis=1)
    assert gaps.min() >= PASS_M
    assert departure_wait(jack, (amy + np.array([0.0, 3.0]),), fps) == 0  # her way is elsewhere: no wait


def _hug(partner):
    return Order("interact", text="they hug", partner=partner, role="mutual", action="hug")


def test_walks_that_set_off_together_from_a_hug_do_not_cross_through_each_other(grid, bodies):
    """They hug between the window and the bookshelf, then each walks to the other's side: the walks
    pass clear (on the old code they crossed, roots 0.1 m apart)."""
    orders = {"Amy": [(_hug("Jack"), None), (Order("walk", "bookshelf"), grid.object("Bookshelf"))],
              "Jack": [(_hug("Amy"), None), (Order("walk", "window"), grid.object("Window"))]}
    starts = {"Amy": (np.array([-1.2, -0.9]), 0.0), "Jack": (np.array([1.2, -0.9]), np.pi)}
    results = animate_cast(orders, bodies, grid, 30.0, rng_factory, starts)
    (amy, amy_frames), (jack, jack_frames) = results["Amy"], results["Jack"]
    hug_end = amy_frames[0][1]
    assert jack_frames[0][1] == hug_end
    end = min(len(amy.root_translation), len(jack.root_translation))
    gaps = np.linalg.norm(amy.root_translation[hug_end:end, :2] - jack.root_translation[hug_end:end, :2], axis=1)
    assert gaps.min() >= min(gaps[0], PASS_M) - 0.05, f"closest {gaps.min():.2f} m at {hug_end + gaps.argmin()}"
    assert np.linalg.norm(amy.root_translation[-1, :2] - grid.object("Bookshelf").bounds[:, :2].mean(0)) < 1.5
    assert np.linalg.norm(jack.root_translation[-1, :2] - grid.object("Window").bounds[:, :2].mean(0)) < 1.5


def test_a_walk_over_to_someone_arrives_on_his_side_of_her_not_through_her(tmp_path, bodies):
    """Corpus 134 (scenes' acceptance run 134:1, HHP 0.173): 'Amy walks to the TV. Jack walks over to
    Amy.' He came round the bed from the south but went to the spot north of her (nearest his start
    as the crow flies), straight through her (roots 0.07 m apart). Now he stops on the side he comes
    from, clear of her all the way."""
    if not library_available():
        pytest.skip("sweethome3d-furniture is not installed")
    scene_path, _ = write_corpus_scene(134, tmp_path / "files")
    shot = create_shot(tmp_path / "shot.usda", ShotParams(scene_asset=scene_path.resolve()))
    build(Shot(shot), registry(), only=["scene"])
    grid = load_scene_grid(Usd.Stage.Open(str(shot)))
    orders = {"Amy": [(Order("walk", "tv"), grid.object("TV"))], "Jack": [(Order("walk", partner="Amy"), None)]}
    results = animate_cast(orders, bodies, grid, 30.0, rng_factory)
    amy, jack = (results[name][0].root_translation[:, :2] for name in ("Amy", "Jack"))
    first, last = results["Jack"][1][0]
    gaps = np.linalg.norm(amy[first:last] - jack[first:last], axis=1)
    assert gaps.min() >= PASS_M, f"closest {gaps.min():.2f} m at frame {first + gaps.argmin()}"
    assert PERSON_GAP_M[0] - 0.05 <= gaps[-1] <= PERSON_GAP_M[-1] + 0.05


def _corpus_grid(seed, folder):
    if not library_available():
        pytest.skip("sweethome3d-furniture is not installed")
    scene_path, _ = write_corpus_scene(seed, folder / "files")
    shot = create_shot(folder / "shot.usda", ShotParams(scene_asset=scene_path.resolve()))
    build(Shot(shot), registry(), only=["scene"])
    return load_scene_grid(Usd.Stage.Open(str(shot)))


def test_after_a_hug_in_a_gap_the_one_in_the_way_leaves_first(tmp_path, bodies):
    """Corpus 135 (acceptance run 135:1): 'Amy walks to the TV. Jack walks over to Amy. They hug. Amy
    sits down on the bench. Jack walks to the door.' They hug where furniture leaves a gap no wider
    than him, her way to the bench goes through his place: she walked through him (roots 0.21 m
    apart). Now he sets off first and she follows once her way is clear."""
    grid = _corpus_grid(135, tmp_path)
    bench, tv, door = (next(obj for obj in grid.objects if obj.label == label) for label in ("bench", "tv", "door"))
    orders = {"Amy": [(Order("walk", "tv"), tv), (_hug("Jack"), None), (Order("walk", "bench"), bench),
                      (Order("sit", "bench"), bench)],
              "Jack": [(Order("walk", partner="Amy"), None), (_hug("Amy"), None), (Order("walk", "door"), door)]}
    results = animate_cast(orders, bodies, grid, 30.0, rng_factory)
    (amy, amy_frames), (jack, jack_frames) = results["Amy"], results["Jack"]
    hug_end = amy_frames[1][1]
    end = min(amy_frames[2][1], jack_frames[2][1])
    gaps = np.linalg.norm(amy.root_translation[hug_end:end, :2] - jack.root_translation[hug_end:end, :2], axis=1)
    assert gaps.min() >= min(gaps[0], PASS_M) - 0.05, f"closest {gaps.min():.2f} m at {hug_end + gaps.argmin()}"
