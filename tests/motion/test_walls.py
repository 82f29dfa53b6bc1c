"""Bodies clear of walls and furniture (issue 15 HSP) on generated apartments composed by the scene
module: where one stands by a person and the ways people walk leave room for the arms, not only for
the legs the walkable grid was eroded for (its 0.15 m agent radius)."""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.motion.generators import PERSON_GAP_M, arm_room, floor_path, person_spots, standing_state
from pipeline.motion.locomotion import walk
from pipeline.motion.module import animate_cast
from pipeline.motion.pose import yaw_of
from pipeline.plot.orders import Order
from pipeline.seeding import seeded_rng

#: Corpus 112: a partition wall (Wall_5, x 3.81-3.91 m) with a doorway at y 0.66-1.45 m; Amy by the TV
#: east of it, Jack coming from the west through the doorway (the acceptance run's 112:1: his spot by
#: her was 0.18 m from the wall, his arm in it while they hugged). Corpus 107: a dining chair 0.35 m
#: from the outer wall (Wall_1, y = 0), the short way from the room's south-east corner past it, a
#: 0.62 m gap between the table's end and the east wall the other (107:0: his arm in Wall_1).
PARTITION_SEED, AISLE_SEED = 112, 107
AMY_BY_TV, JACK_WEST = np.array([4.27, 2.52]), np.array([1.42, 1.78])
CORNER, BY_TV = np.array([6.92, 0.72]), np.array([4.28, 2.03])


@pytest.fixture(scope="module")
def jack():
    return build_body(0.0, 0)


def _markers_inside(body, scene, motion) -> np.ndarray:
    """Return how many of the body's markers lie inside the scene, per frame, (T,) int."""
    world = forward_kinematics(body, motion.joint_rotations, motion.root_translation)
    markers = skin(body, world, "markers")
    return scene.sdf.inside(markers.reshape(-1, 3)).reshape(markers.shape[:2]).sum(axis=1)


def test_spots_by_a_person_keep_the_standing_body_out_of_a_wall(composed, jack):
    """Every spot offered by Amy (beside the partition) holds Jack's standing body, facing her,
    clear of the scene: none puts his shoulder against Wall_5."""
    scene = composed(PARTITION_SEED)[1]
    spots = person_spots(scene, AMY_BY_TV, JACK_WEST)
    assert len(spots)
    assert np.all(np.linalg.norm(spots - AMY_BY_TV, axis=1) <= PERSON_GAP_M[-1] + 1e-6)
    for spot in spots:
        state = standing_state(jack, spot, float(yaw_of(AMY_BY_TV - spot)))
        world = forward_kinematics(jack, np.asarray(state.rotations)[None], np.asarray(state.root)[None])
        markers = skin(jack, world, "markers")[0].astype(np.float64)
        assert not scene.sdf.inside(markers).any(), f"spot {spot.round(2)}: markers in the scene"


def test_a_walk_over_to_someone_by_a_wall_waits_clear_of_it(composed, jack):
    """'Jack walks over to Amy' through the partition's doorway: neither the walk nor the standing at
    its end puts his arm in the wall (112:1 had up to 10 markers in Wall_5 for 3 s)."""
    scene = composed(PARTITION_SEED)[1]
    orders = {"Jack": [(Order("walk", partner="Amy"), None), (Order("stay"), None)],
              "Amy": [(Order("stay", hold=True), None)]}
    starts = {"Jack": (JACK_WEST, 0.0), "Amy": (AMY_BY_TV, np.pi / 2)}
    results = animate_cast(orders, {"Jack": jack, "Amy": build_body(1.0, 2)}, scene, 30.0,
                           lambda name, index: seeded_rng(PARTITION_SEED, "motion", name, index), starts)
    motion, frames = results["Jack"]
    inside = _markers_inside(jack, scene, motion)
    assert inside[frames[1][0]:frames[1][1]].sum() == 0  # waiting by her
    assert inside.mean() < 0.05


def test_a_walk_takes_the_way_with_room_for_the_arms(composed, jack):
    """From the south-east corner of 107 to the TV: the way past the dining chair (0.35 m from
    Wall_1) fits the legs only; the walk goes round by the 0.62 m gap (a fingertip may brush the
    table's corner there: the old way had the arm in the wall for a second, ~150 marker-frames)."""
    scene = composed(AISLE_SEED)[1]
    path = floor_path(scene, CORNER, BY_TV)
    along = np.concatenate([np.linspace(a, b, max(2, int(np.linalg.norm(b - a) / 0.05)))
                            for a, b in zip(path[:-1], path[1:])])
    middle = along[(np.linalg.norm(along - CORNER, axis=1) > 0.5) & (np.linalg.norm(along - BY_TV, axis=1) > 0.5)]
    shoulder = scene.sdf.query(np.column_stack([middle, np.full(len(middle), 1.15)]))
    assert shoulder.min() >= 0.25, f"the way passes {shoulder.min():.2f} m from a wall at shoulder height"
    motion = walk(jack, standing_state(jack, CORNER, float(yaw_of(path[1] - path[0]))), path, 30.0,
                  np.random.default_rng(AISLE_SEED))
    assert _markers_inside(jack, scene, motion).sum() <= 10


def test_arm_room_of_no_points_is_empty(composed):
    """A ring by a person with no free point on it (corpus 300:1's build stopped on that)."""
    scene = composed(AISLE_SEED)[1]
    assert arm_room(scene, np.zeros((0, 2))).shape == (0,)
    assert arm_room(scene, CORNER[None]).shape == (1,)
