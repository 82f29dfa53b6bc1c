"""The sit check measures the seated body against its own depth (issue 15: sit success 100 %).

A body's hip joints rest its buttocks' depth over what it sits on: 0.081-0.108 m over the cast's
bodies. A fixed 10 cm tolerance failed most women sitting on the seat's top; a pelvis a cell of
phantom SDF high (the bucket seat before its air pockets were taken out: 0.118-0.125 m over)
still fails.
"""
import numpy as np
import pytest

from pipeline.body.model import build_body
from pipeline.metrics.report import SEAT_TOLERANCE_M, buttocks_depth, seat_check, seat_tolerance

SEAT = {"kind": "seat", "seat": "sit", "height_m": 0.45,
        "surface": [[-0.3, -0.3, 0.45], [0.3, -0.3, 0.45], [0.3, 0.3, 0.45], [-0.3, 0.3, 0.45]]}
#: The bodies' clearance of the SDF, metres (lying.LIE_CLEARANCE_M, seat's generators).
CLEARANCE_M = 0.012


def _resting(body) -> np.ndarray:
    return np.array([0.0, 0.0, SEAT["height_m"] + buttocks_depth(body) + CLEARANCE_M])


@pytest.mark.parametrize("gender, seed", [(1.0, 0), (1.0, 4), (0.0, 3)])
def test_a_body_resting_on_the_seat_passes_and_one_lifted_fails(gender, seed):
    body = build_body(gender, seed)
    assert buttocks_depth(body) + CLEARANCE_M > SEAT_TOLERANCE_M  # the fixed 10 cm failed this body
    assert seat_check(_resting(body), SEAT, body)
    assert not seat_check(_resting(body) + [0.0, 0.0, 0.03], SEAT, body)
    assert not seat_check(_resting(body) + [0.5, 0.0, 0.0], SEAT, body)  # not over the seat


def test_a_pelvis_a_cell_high_fails_and_without_a_body_the_tolerance_is_fixed():
    body = build_body(0.0, 0)
    assert seat_tolerance(SEAT, body) < 0.118
    assert not seat_check(np.array([0.0, 0.0, SEAT["height_m"] + 0.118]), SEAT, body)
    assert seat_tolerance(SEAT) == SEAT_TOLERANCE_M


def test_hips_by_a_fold_of_the_bedding_are_over_the_bed_and_over_a_corner_s_floor_are_not():
    """Fresh corpus 401:1: Amy sat on the bed's edge; the check's height is the top of the bedding within
    0.1 m of her hips (lying.support_height), 8 cm over the mattress right under her, and the seat check
    found no seat top there (sit 0). An L-shaped sofa's inner corner still holds no seat."""
    from pipeline.scene.procedural import FLOOR, WOOD, box
    from pipeline.scene.room import Room, SceneObject
    from tests.scenes.conftest import room_grid

    bed = [box((0.0, 0.0, 0.0), (1.4, 2.0, 0.55), WOOD), box((0.9, 0.88, 0.55), (1.3, 1.2, 0.63), WOOD)]
    sofa = [box((3.0, 0.0, 0.0), (3.6, 1.6, 0.45), WOOD), box((3.0, 1.0, 0.0), (4.6, 1.6, 0.45), WOOD)]
    room = Room("bedding", [SceneObject("Floor", "floor", [box((-1, -1, -0.05), (5, 3, 0.0), FLOOR)], np.eye(4)),
                            SceneObject("Bed", "bed", bed, np.eye(4)), SceneObject("Sofa", "sofa", sofa, np.eye(4))],
                [], np.array([[-1.0, -1.0, 0.0], [5.0, 3.0, 2.5]]))
    grid = room_grid(room)
    body = build_body(1.0, 2)
    on_bed = {"kind": "seat", "seat": "sit", "height_m": 0.63,
              "surface": [[0.0, 0.0], [1.4, 0.0], [1.4, 2.0], [0.0, 2.0]]}
    hips = np.array([1.1, 0.8, 0.55 + 0.09])
    assert seat_check(hips, on_bed, body, grid)
    assert not seat_check(hips + [0.0, 0.0, 0.15], on_bed, body, grid)
    hull = {"kind": "seat", "seat": "sit", "height_m": 0.45,
            "surface": [[3.0, 0.0], [3.6, 0.0], [4.6, 1.0], [4.6, 1.6], [3.0, 1.6]]}
    assert seat_check(np.array([3.3, 0.5, 0.53]), hull, body, grid)
    assert not seat_check(np.array([4.1, 0.7, 0.53]), hull, body, grid)  # over the inner corner's floor
