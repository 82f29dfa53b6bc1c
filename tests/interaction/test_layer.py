"""The motion layer records which library interaction an interact order became, and how close the text was."""
from pipeline.motion.module import _order_frames_layer


def test_interaction_and_similarity_on_the_order_prim():
    checks = {"Amy": [{"kind": "interaction", "frame": 60, "order_index": 2, "interaction": "hug", "similarity": 0.83}]}
    layer = _order_frames_layer({"Amy": [(0, 10), (10, 20), (20, 140)]}, checks)
    prim = layer.GetPrimAtPath("/Shot/Orders/Amy/Order_02")
    assert prim.attributes["crafter:interaction"].default == "hug"
    assert abs(prim.attributes["crafter:similarity"].default - 0.83) < 1e-6
    assert prim.attributes["crafter:endFrame"].default == 139
