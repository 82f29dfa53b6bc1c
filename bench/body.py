"""Body benchmark: numpy LBS frames/s for the full mesh, the proxy and the 67 markers; FK and fit speed.

Run: ``.venv/bin/python bench/body.py`` (``make bench`` runs every bench script).
"""
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pipeline.body.fit import fit_pose_to_markers  # noqa: E402
from pipeline.body.kinematics import forward_kinematics, rest_pose  # noqa: E402
from pipeline.body.model import build_body  # noqa: E402
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply  # noqa: E402
from pipeline.body.skinning import skin  # noqa: E402


def _rate(function, frames, repeats=3):
    best = min(_timed(function) for _ in range(repeats))
    return frames / best


def _timed(function):
    started = time.perf_counter()
    function()
    return time.perf_counter() - started


def main() -> None:
    started = time.perf_counter()
    body = build_body(0.0, 0)
    print(f"build_body (anny cache warm): {time.perf_counter() - started:.2f} s")
    frames = 300
    rng = np.random.default_rng(0)
    rotations, root = rest_pose(body, frames)
    rotations = quat_multiply(rotations, axis_angle_to_quat(rng.normal(0, 0.2, (frames, body.joint_count, 3))))
    world = forward_kinematics(body, rotations, root)
    print(f"{'what':<28} {'vertices':>8} {'frames/s':>10}")
    print(f"{'forward kinematics':<28} {body.joint_count:>8} {_rate(lambda: forward_kinematics(body, rotations, root), frames):>10.0f}")
    for which, count in (("body", len(body.rest_vertices)), ("proxy", len(body.proxy_vertices)), ("markers", 67)):
        print(f"{'skin ' + which:<28} {count:>8} {_rate(lambda: skin(body, world, which), frames):>10.0f}")
    markers = skin(body, world[:8], "markers")
    print(f"{'fit_pose_to_markers':<28} {67:>8} {_rate(lambda: fit_pose_to_markers(body, markers), 8, repeats=1):>10.1f}")


if __name__ == "__main__":
    main()
