"""Gait figures (issue 14) on joint positions, the same for our motion and for motion capture.

Knee flexion is ``180° - angle(hip -> knee -> ankle)``. A walking run is a stretch of
frames whose pelvis moves faster than ``WALKING_SPEED_MPS`` horizontally. Heel strikes are
found as gait labs find them from coordinates alone (Zeni et al. 2008): a foot strikes when
it is furthest ahead of the pelvis along the direction of travel. A stride runs from one
heel strike to the next of the same foot; its knee curve, resampled to ``CYCLE_SAMPLES``
points, is compared with the reference cycle after the circular shift that fits best
(phase alignment).
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter1d

#: Pelvis speed above which a frame counts as walking, m/s.
WALKING_SPEED_MPS = 0.8
#: Points of a resampled gait cycle.
CYCLE_SAMPLES = 100
#: The issue's targets on walking runs.
TARGETS = {"knee_p2_deg": ("max", 8.0), "knee_p98_deg": ("range", (60.0, 80.0)),
           "pelvis_range_cm": ("max", 4.5), "knee_rms_deg": ("max", 10.0)}


def knee_flexion(hips, knees, ankles) -> np.ndarray:
    """Return knee flexion in degrees, shape of the inputs without the last axis.

    Parameters
    ----------
    hips, knees, ankles : (..., 3) float
        Joint positions, metres.
    """
    thigh = np.asarray(hips, dtype=np.float64) - knees
    shank = np.asarray(ankles, dtype=np.float64) - knees
    cosine = np.sum(thigh * shank, axis=-1) / (np.linalg.norm(thigh, axis=-1) * np.linalg.norm(shank, axis=-1))
    return 180.0 - np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))


def pelvis_speed(pelvis, fps: float) -> np.ndarray:
    """Return the pelvis's horizontal speed (T,) m/s, smoothed over a step (0.25 s) to remove the sway."""
    xy = gaussian_filter1d(np.asarray(pelvis, dtype=np.float64)[:, :2], 0.25 * fps, axis=0, mode="nearest")
    return np.linalg.norm(np.gradient(xy, axis=0), axis=1) * fps


def walking_runs(pelvis, fps: float, min_seconds: float = 1.0) -> list[tuple[int, int]]:
    """Return ``[start, end)`` frame ranges where the pelvis walks faster than ``WALKING_SPEED_MPS``.

    Parameters
    ----------
    pelvis : (T, 3) float
        Metres.
    min_seconds : float
        Shorter runs are dropped (too short to hold a stride).
    """
    fast = pelvis_speed(pelvis, fps) > WALKING_SPEED_MPS
    edges = np.flatnonzero(np.diff(np.concatenate([[0], fast.astype(np.int8), [0]])))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2]) if b - a >= min_seconds * fps]


def heel_strikes(ankle, pelvis, fps: float) -> np.ndarray:
    """Return the frames (k,) where a foot is furthest ahead of the pelvis.

    Parameters
    ----------
    ankle, pelvis : (T, 3) float
        One ankle and the pelvis, metres.
    """
    pelvis = np.asarray(pelvis, dtype=np.float64)
    velocity = np.gradient(gaussian_filter1d(pelvis[:, :2], 0.25 * fps, axis=0, mode="nearest"), axis=0)
    direction = velocity / np.maximum(np.linalg.norm(velocity, axis=1, keepdims=True), 1e-9)
    ahead = np.sum((np.asarray(ankle, dtype=np.float64)[:, :2] - pelvis[:, :2]) * direction, axis=1)
    ahead = gaussian_filter1d(ahead, 0.02 * fps, mode="nearest")
    peak = (ahead[1:-1] > ahead[:-2]) & (ahead[1:-1] >= ahead[2:]) & (ahead[1:-1] > 0.1)
    return np.flatnonzero(peak) + 1


def cycle_curves(values, strikes, samples: int = CYCLE_SAMPLES) -> np.ndarray:
    """Return ``values`` (T,) resampled over each stride between successive ``strikes``, (k-1, samples)."""
    values = np.asarray(values, dtype=np.float64)
    curves = []
    for a, b in zip(strikes[:-1], strikes[1:]):
        phase = np.linspace(0.0, 1.0, samples, endpoint=False)
        curves.append(np.interp(a + phase * (b - a), np.arange(len(values)), values))
    return np.asarray(curves).reshape(-1, samples)


def aligned_rms(curve, reference) -> float:
    """Return the RMS difference of two cycles (samples,) after the circular shift that fits best."""
    shifts = np.stack([np.roll(reference, k) for k in range(len(reference))])
    return float(np.sqrt(np.min(np.mean((shifts - curve) ** 2, axis=1))))


def gait_figures(pelvis, hips, knees, ankles, fps: float, reference_cycle=None) -> dict:
    """Return the issue's gait figures of one walking stretch.

    Parameters
    ----------
    pelvis : (T, 3) float
        Metres.
    hips, knees, ankles : (T, 2, 3) float
        (left, right) joints, metres.
    reference_cycle : (CYCLE_SAMPLES,) float, optional
        Mocap knee flexion over a stride from heel strike, degrees.

    Returns
    -------
    dict
        ``frames``, ``speed_mps`` (mean), ``knee_p2_deg``, ``knee_p98_deg``,
        ``knee_at_strike_deg`` (mean at detected heel strikes), ``strides`` (count),
        ``pelvis_range_cm`` (median per stride), ``stride_m``, ``period_s`` (medians),
        ``knee_cycle`` (CYCLE_SAMPLES,) mean stride curve or None, ``knee_rms_deg``
        (mean over strides against the reference) or None.
    """
    pelvis = np.asarray(pelvis, dtype=np.float64)
    flexion = knee_flexion(hips, knees, ankles)
    figures = {"frames": len(pelvis), "speed_mps": float(pelvis_speed(pelvis, fps).mean()),
               "knee_p2_deg": float(np.percentile(flexion, 2)), "knee_p98_deg": float(np.percentile(flexion, 98))}
    ranges, lengths, periods, curves, at_strike = [], [], [], [], []
    for k in range(2):
        strikes = heel_strikes(ankles[:, k], pelvis, fps)
        at_strike += list(flexion[strikes, k])
        for a, b in zip(strikes[:-1], strikes[1:]):
            ranges.append(np.ptp(pelvis[a:b + 1, 2]))
            lengths.append(np.linalg.norm(ankles[b, k, :2] - ankles[a, k, :2]))
            periods.append((b - a) / fps)
        curves.append(cycle_curves(flexion[:, k], strikes))
    curves = np.concatenate(curves)
    figures.update(knee_at_strike_deg=float(np.mean(at_strike)) if at_strike else None, strides=len(ranges),
                   pelvis_range_cm=100 * float(np.median(ranges)) if ranges else None,
                   stride_m=float(np.median(lengths)) if lengths else None,
                   period_s=float(np.median(periods)) if periods else None,
                   knee_cycle=curves.mean(axis=0) if len(curves) else None, knee_rms_deg=None)
    if reference_cycle is not None and len(curves):
        figures["knee_rms_deg"] = float(np.mean([aligned_rms(c, reference_cycle) for c in curves]))
    return figures


def misses(figures: dict) -> list[str]:
    """Return one line per issue target that ``figures`` (from :func:`gait_figures`) misses."""
    lines = []
    for key, (sense, limit) in TARGETS.items():
        value = figures.get(key)
        if value is None:
            continue
        if sense == "max" and value > limit:
            lines.append(f"{key} = {value:.2f} > {limit:g}")
        elif sense == "range" and not limit[0] <= value <= limit[1]:
            lines.append(f"{key} = {value:.2f} outside {limit[0]:g}-{limit[1]:g}")
    return lines
