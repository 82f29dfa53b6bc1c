""""Jack watches her" while Amy paces: the look at her is a 3 s clip, and his gaze stays on her while he
idles on after it (``gaze.WATCHING``), following her along the window; a nod at her lets go after the nod."""
import numpy as np

from pipeline.body.model import build_body
from pipeline.motion.gaze import head_frames
from pipeline.plot.orders import Order


def _angle_deg(a, b):
    a = a / np.linalg.norm(a, axis=1, keepdims=True)
    b = b / np.linalg.norm(b, axis=1, keepdims=True)
    return np.degrees(np.arccos(np.clip((a * b).sum(axis=1), -1.0, 1.0)))


def test_a_watcher_keeps_his_eyes_on_her_while_she_paces():
    from bench.scenarios.presets import preset_grid, rng_factory
    from pipeline.motion.module import animate_cast

    grid = preset_grid("living_room")
    bodies = {"Jack": build_body(0.0, 1), "Amy": build_body(1.0, 2)}
    starts = {"Jack": (np.array([0.3, -0.6]), 0.0), "Amy": (np.array([-1.0, -1.6]), 0.0)}
    results = {}
    for action in ("look", "nod"):
        orders = {"Jack": [(Order("act", action=action, partner="Amy", together=(("Amy", 0),)), None)],
                  "Amy": [(Order("act", action="pace", text="paces"), None)]}
        animated = animate_cast(orders, bodies, grid, 30.0, rng_factory, starts)
        (jack, _), (amy, _) = animated["Jack"], animated["Amy"]
        hold = next(s for s in jack.segments if s.generator == "hold")
        frames = np.arange(hold.start + 20, hold.end - 5)
        eyes, forward = head_frames(bodies["Jack"], jack.world(bodies["Jack"]))
        her = head_frames(bodies["Amy"], amy.world(bodies["Amy"]))[0]
        off = _angle_deg(forward[frames, :2], her[frames, :2] - eyes[frames, :2])
        bearing = np.degrees(np.unwrap(np.arctan2(*(her[frames, :2] - eyes[frames, :2]).T[::-1])))
        results[action] = (off, np.ptp(bearing))
    off, sweep = results["look"]
    assert sweep > 20.0  # she walks to and fro across his view: the check is not of a still target
    assert np.percentile(off, 90) < 20.0, np.percentile(off, 90)
    assert np.percentile(results["nod"][0], 90) > 25.0  # a nod's gaze is let go after it
