"""Issue 13 pace on the bodies: one who hurries speeds up and brakes harder than an ordinary walker.

'Tom kicks Lena in the shin, then runs out of the room.' (probe s54): a 2.4 m run to the door
peaked at 1.26 m/s, inside the ordinary walk's speeds, because a run sped up from standing at the
ordinary walker's 1.4 m/s^2 and had to brake again before it got going.
"""
import numpy as np

from pipeline.motion.locomotion import ORDINARY_SPEED_MPS, hurry_ramp, timed_path


def _peak_mps(length_m: float, cruise_mps: float, fps: float = 30.0) -> float:
    xy = np.column_stack([np.linspace(0.0, length_m, 200), np.zeros(200)])
    return float(np.diff(timed_path(xy, cruise_mps, fps)).max() * fps)


def test_a_short_run_gets_past_a_walk_and_an_ordinary_walk_is_unchanged():
    assert hurry_ramp(ORDINARY_SPEED_MPS[0]) == hurry_ramp(ORDINARY_SPEED_MPS[1]) == 1.0
    assert hurry_ramp(0.5) == 1.0  # a tiptoe keeps the ordinary ramps
    assert 1.5 < hurry_ramp(2.4) <= 2.0
    # A run asked at 2.4 m/s over 2.4 m peaks well above the fastest ordinary walk (was about 1.8 m/s).
    assert _peak_mps(2.4, 2.4) >= 2.1
    # An ordinary walk over the same way: as before, sqrt(2 d a_start a_stop / (a_start + a_stop)) at most.
    assert _peak_mps(2.4, 1.2) <= 1.2 + 1e-6
    assert _peak_mps(1.0, 1.2) <= np.sqrt(2 * 1.0 * 1.4 * 1.2 / 2.6) + 0.02
