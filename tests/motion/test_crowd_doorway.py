"""People clear of each other after a hug in a doorway (issue 15, HHP): the shots of the scenes
bench (``bench/scenes.py``) where both walk off through the doorway they hugged in, built through
the pipeline up to the motion module; and a walk that has no way round someone standing is reported."""
import json

import numpy as np
import pytest
from pxr import Usd

from pipeline.graph import build
from pipeline.modules import registry
from pipeline.motion.crowd import THROUGH_M
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order
from pipeline.scene.corpus import write_corpus_scene
from pipeline.scene.furniture import library_available
from pipeline.seeding import seeded_rng
from pipeline.shot import Shot, ShotParams, create_shot
from pipeline.usdio.skel import read_bodies

CAST = {"Amy": "female", "Jack": "male"}


def _motion_shot(tmp_path, seed, plot):
    """Build the scenes bench's shot (scene ``seed``, ``plot``) up to the motion module; return its stage."""
    if not library_available():
        pytest.skip("sweethome3d-furniture is not installed")
    scene_path, _ = write_corpus_scene(seed, tmp_path / "files")
    shot = create_shot(tmp_path / "shot.usda", ShotParams(plot=plot, cast=CAST, scene_asset=scene_path.resolve(),
                                                          seed=seed))
    build(Shot(shot), registry(), only=["scene", "orders", "cast", "motion"])
    return Usd.Stage.Open(str(shot))


def _roots(stage, name):
    """The character's root xy per frame, (T, 2) metres, from its motion clips."""
    from pipeline.metrics.stage import stage_motions

    return stage_motions(stage, read_bodies(stage))[name].root_translation[:, :2]


def _frames(stage, name, index):
    order = stage.GetPrimAtPath(f"/Shot/Orders/{name}/Order_{index:02d}")
    return order.GetAttribute("crafter:startFrame").Get(), order.GetAttribute("crafter:endFrame").Get()


@pytest.mark.parametrize("seed, jack_first", [(129, True), (135, False)])
def test_after_a_hug_in_a_doorway_the_one_in_it_goes_through_first(tmp_path, seed, jack_first):
    """Scenes 129 and 135 (session 7's acceptance run: HHP 0.074 and 0.067): they hug in the doorway
    of a partition, Jack in it, Amy on its far side; then both go through it, she to a seat, he to the
    door. Each walk passed near the other standing, so plot order sent Amy first, straight through
    Jack (roots 0.12 and 0.10 m apart). Now Jack, whose walk keeps the most room, goes first and she
    follows once he is through: never nearer than they stood after the hug. Since session 12 Amy, walked
    over to, keeps her place for the hug (motion keeps_place): in scene 135 Jack comes on to her by the TV,
    nobody hugs in the doorway and she may set off first; they still never come nearer, nor pass through."""
    things = {129: ("TV", "easy chair"), 135: ("TV", "bench")}[seed]
    plot = (f"Amy walks to the {things[0]}. Jack walks over to Amy. They hug. Amy sits down on the {things[1]}. "
            "Jack walks to the door.")
    stage = _motion_shot(tmp_path, seed, plot)
    amy, jack = _roots(stage, "Amy"), _roots(stage, "Jack")
    hug_end = _frames(stage, "Amy", 1)[1] + 1
    assert _frames(stage, "Jack", 1)[1] + 1 == hug_end
    end = min(_frames(stage, "Amy", 2)[1], _frames(stage, "Jack", 2)[1])
    gaps = np.linalg.norm(amy[hug_end:end] - jack[hug_end:end], axis=1)
    assert gaps.min() >= gaps[0] - 0.05, f"closest {gaps.min():.2f} m at frame {hug_end + gaps.argmin()}"
    # Jack set off first: he is 0.1 m from where the hug left him before she is.
    off = [int(np.argmax(np.linalg.norm(roots[hug_end:end] - roots[hug_end], axis=1) > 0.1)) for roots in (jack, amy)]
    assert 0 < off[0] < off[1] or not jack_first, f"Jack set off {off[0]} frames after the hug, Amy {off[1]}"
    checks = [json.loads(c) for c in stage.GetPrimAtPath("/Shot/Orders/Amy").GetAttribute(
        "crafter:motionChecks").Get()]
    assert not [c for c in checks if c["kind"] == "through"]


def test_a_walk_with_no_way_round_someone_standing_says_so(composed):
    """Jack stays in scene 129's partition doorway the whole time while Amy walks from the far side
    to the easy chair: the only way goes through him. The walk is kept (the plot asks for it) and its
    ``through`` check names Jack, the frame and the gap, for the build to warn."""
    from pipeline.body.model import build_body

    grid = composed(129)[1]
    chair = next(obj for obj in grid.objects if obj.label == "easy_chair")
    orders = {"Amy": [(Order("walk", "easy_chair"), chair)], "Jack": [(Order("stay", hold=True), None)]}
    starts = {"Amy": (np.array([4.70, 2.15]), np.pi), "Jack": (np.array([4.27, 1.99]), 0.0)}
    bodies = {"Amy": build_body(1.0, 2), "Jack": build_body(0.0, 0)}
    results = animate_cast(orders, bodies, grid, 30.0, lambda name, index: seeded_rng(129, "motion", name, index),
                           starts)
    amy, jack = (results[name][0].root_translation[:, :2] for name in ("Amy", "Jack"))
    through = [c for c in results["Amy"][0].checks if c["kind"] == "through"]
    assert len(through) == 1 and through[0]["person"] == "Jack" and through[0]["order_index"] == 0
    frame = through[0]["frame"]
    assert through[0]["gap_m"] == pytest.approx(np.linalg.norm(amy[frame] - jack[frame]), abs=1e-3)
    assert through[0]["gap_m"] < THROUGH_M
    assert not [c for c in results["Jack"][0].checks if c["kind"] == "through"]


def test_one_standing_in_the_doorway_steps_aside_for_the_one_coming_through(composed):
    """After a hug in scene 129's partition doorway, Jack in it and Amy just past it, each goes
    the other's way: she west through the doorway to the easy chair, he east to the fridge. The
    doorway is one body wide, so whoever goes first must pass through the other standing: on
    fc6c8fd both set off together and their roots came 0.11 m apart at frame 31, each walk with a
    ``through`` check (bench 322:1 is the same swap: 0.20 m, HHP 0.071). Now Jack, waiting, first
    steps out of her way (an ``aside`` walk of his order 0 before its frames start), she passes him clear,
    and he sets off from where he stepped: never nearer than they stood, and nobody goes through. He
    side-steps there, keeping his facing (``step_to(keep_facing=True)``)."""
    from pipeline.body.model import build_body

    grid = composed(129)[1]
    chair, fridge = (next(obj for obj in grid.objects if obj.label == label) for label in ("easy_chair", "refrigerator"))
    orders = {"Amy": [(Order("walk", "easy_chair"), chair)], "Jack": [(Order("walk", "refrigerator"), fridge)]}
    amy_xy, jack_xy = np.array([4.70, 2.15]), np.array([4.27, 1.99])
    starts = {"Amy": (amy_xy, -np.pi / 2), "Jack": (jack_xy, np.pi / 2)}  # facing each other
    bodies = {"Amy": build_body(1.0, 2), "Jack": build_body(0.0, 0)}
    results = animate_cast(orders, bodies, grid, 30.0, lambda name, index: seeded_rng(129, "motion", name, index),
                           starts)
    (amy, amy_frames), (jack, jack_frames) = results["Amy"], results["Jack"]
    gaps = np.linalg.norm(amy.root_translation[:, :2] - jack.root_translation[:, :2], axis=1)
    assert gaps.min() >= gaps[0] - 0.05, f"closest {gaps.min():.2f} m at frame {gaps.argmin()}"
    assert not [c for c in amy.checks + jack.checks if c["kind"] == "through"]
    aside = jack.segments[0]
    assert (aside.order_index, aside.generator, aside.start) == (0, "aside", 0)
    assert jack_frames[0][0] == aside.end > 0 and amy_frames[0][0] == 0
    stepped = jack.root_translation[aside.end - 1, :2]
    assert np.linalg.norm(stepped - jack_xy) > 0.3  # out of the doorway, off her way
    # He side-steps, facing her as he stood (he turned 125 deg to walk there and back, 4.3 s).
    world = jack.world(bodies["Jack"])
    across = world[:aside.end, bodies["Jack"].joint_index("LeftUpLeg"), :2, 3] - \
        world[:aside.end, bodies["Jack"].joint_index("RightUpLeg"), :2, 3]
    turned = np.degrees(np.abs(np.unwrap(np.arctan2(across[:, 1], across[:, 0])) - np.arctan2(*across[0, ::-1])))
    assert turned.max() < 20.0 and aside.end / 30.0 < 3.5, (turned.max(), aside.end)
