import numpy as np

from pipeline.body.kinematics import forward_kinematics, foot_vertex_ids, rest_pose, sole_heights
from pipeline.body.markers import FOOT_MARKER_INDICES, MARKER_NAMES
from pipeline.body.skinning import skin

from body_poses import random_pose

# reference/upstream-sitcom-crafter.md §6, SSM2.json order.
SSM2 = """C7 CLAV LANK LFWT LBAK LBCEP LBSH LBUM LBUST LCHEECK LELB LELBIN LFIN LFRM2 LFTHI LFTHIIN LHEE
LIWR LKNE LKNI LMT1 LMT5 LNWST LOWR LBWT LRSTBEEF LSHO LTHI LTHMB LTIB LTOE MBLLY RANK RFWT RBAK RBCEP
RBSH RBUM RBUSTLO RCHEECK RELB RELBIN RFIN RFRM2 RFRM2IN RFTHI RFTHIIN RHEE RKNE RKNI RMT1 RMT5 RNWST
ROWR RBWT RRSTBEEF RSHO RTHI RTHMB RTIB RTOE STRN T8 LFHD LBHD RFHD RBHD""".split()


def test_names_and_order(male):
    assert len(MARKER_NAMES) == 67 and list(MARKER_NAMES) == SSM2 and list(male.marker_names) == SSM2
    assert [MARKER_NAMES[i] for i in FOOT_MARKER_INDICES] == ["RHEE", "RTOE", "RRSTBEEF", "LHEE", "LTOE", "LRSTBEEF"]
    assert len(set(male.marker_vertices.tolist())) == 67


def test_foot_markers_on_sole_heel_toe(male, female):
    for body in (male, female):
        for side, prefix in (("left", "L"), ("right", "R")):
            foot = body.rest_vertices[foot_vertex_ids(body, side)]
            for name in ("HEE", "TOE", "RSTBEEF"):
                marker = body.rest_vertices[body.marker_vertices[MARKER_NAMES.index(prefix + name)]]
                # On the foot, and within 2 cm of the sole plane.
                assert np.linalg.norm(foot - marker, axis=1).min() < 1e-6
                assert marker[2] - foot[:, 2].min() < 0.02, (prefix + name, marker)
            heel = body.rest_vertices[body.marker_vertices[MARKER_NAMES.index(prefix + "HEE")]]
            toe = body.rest_vertices[body.marker_vertices[MARKER_NAMES.index(prefix + "TOE")]]
            assert heel[1] > foot[:, 1].max() - 0.02 and toe[1] < foot[:, 1].min() + 0.02


def test_markers_are_anatomical(male):
    position = dict(zip(MARKER_NAMES, male.marker_rest_positions))
    for name in MARKER_NAMES:
        if name[0] in "LR" and name not in ("LBUST", "RBUSTLO", "RFRM2IN", "LIWR"):
            mirror = {"L": "R", "R": "L"}[name[0]] + name[1:]
            assert np.linalg.norm(position[name] * [-1, 1, 1] - position[mirror]) < 0.02, name
            assert position[name][0] * (1 if name[0] == "L" else -1) > 0, name
    assert position["CLAV"][1] < position["C7"][1] and position["STRN"][1] < position["T8"][1]
    assert position["LFHD"][2] > position["LCHEECK"][2] > position["LSHO"][2] > position["LKNE"][2] > position["LANK"][2]
    assert position["LTOE"][1] < position["LHEE"][1]


def test_markers_move_with_the_body(female):
    rotations, root = random_pose(female, 4, seed=5)
    moved = skin(female, forward_kinematics(female, rotations, root), "markers")
    shifted = skin(female, forward_kinematics(female, rotations, root + [1.0, 2.0, 0.5]), "markers")
    np.testing.assert_allclose(shifted - moved, np.broadcast_to([1.0, 2.0, 0.5], moved.shape), atol=1e-5)
    assert np.linalg.norm(moved - female.marker_rest_positions, axis=-1).mean() > 0.05


def test_soles_on_floor_at_rest(male):
    world = forward_kinematics(male, *rest_pose(male, 1))
    np.testing.assert_allclose(sole_heights(male, world), 0.0, atol=1e-5)
