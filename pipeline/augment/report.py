"""What the augmentation layers recorded, for ``crafter-stage check``.

``check_augment(stage)`` returns the facts (seams, lingering, collision revision, planted
feet, hand poses) and one warning per collision left unresolved, so a narrow-aisle failure shows up
in the check rather than only in the layer.
"""
from __future__ import annotations

from pipeline.augment.timeline import ORDERS_PATH, read_json_lines


def check_augment(stage) -> tuple[dict, list[str]]:
    """Return (facts, warnings) from the composed stage's augmentation records.

    Returns
    -------
    facts : dict
        ``{"sync": {"seams", "worst_seam_ratio", "lingers"}, "collision": {"pairs",
        "revisions", "remaining"}, "feet": [{"character", "frames_moved", "max_offset_m", "capped_frames"}],
        "hands": [{"character", "order", "pose", "similarity"}]}``,
        each key present only where its layer is in the stack.
    warnings : list of str
    """
    orders = stage.GetPrimAtPath(ORDERS_PATH)
    facts, warnings = {}, []
    sync = read_json_lines(orders, "crafter:sync")
    if sync:
        seams = [r for r in sync if r["kind"] == "seam"]
        facts["sync"] = {"seams": len(seams), "worst_seam_ratio": max((r["ratio"] for r in seams), default=None),
                         "lingers": [r for r in sync if r["kind"] == "linger"]}
    collisions = read_json_lines(orders, "crafter:collisions")
    if collisions:
        remaining = [r for r in collisions if r["kind"] == "remaining"]
        facts["collision"] = {"pairs": {r["pair"]: {"before": r["before"], "after": r["after"]}
                                        for r in collisions if r["kind"] == "pair"},
                              "revisions": sum(r["kind"] in ("warp", "detour") for r in collisions),
                              "remaining": remaining}
        warnings += [f"{ORDERS_PATH}: {' and '.join(r['characters'])} still collide on frames "
                     f"{r['frames'][0]}-{r['frames'][1]} (peak {r['peak_m2']} m²): {r['note']}" for r in remaining]
    feet = read_json_lines(orders, "crafter:feet")
    if feet:
        facts["feet"] = feet
    hands = []
    for character in (orders.GetChildren() if orders else []):
        for order in character.GetChildren():
            pose = order.GetAttribute("crafter:handPose")
            if pose and pose.HasAuthoredValue():
                hands.append({"character": character.GetName(), "order": order.GetName(), "pose": pose.Get(),
                              "similarity": order.GetAttribute("crafter:handPoseSimilarity").Get()})
    if hands:
        facts["hands"] = hands
    return facts, warnings
