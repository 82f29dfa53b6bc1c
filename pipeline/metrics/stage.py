"""Metrics of a composed shot: read every character's animation back from USD and measure.

What is measured is what a viewer sees: the composed ``/Shot/Cast/<Char>/Anim`` with
every override layer applied, against the promises the motion module recorded
(``crafter:motionChecks`` on ``/Shot/Orders/<Char>``).
"""
from __future__ import annotations

import json

from pxr import Usd

from pipeline.motion.types import Motion
from pipeline.usdio.skel import read_animation


def stage_animations(stage: Usd.Stage, bodies: dict) -> dict:
    """Return ``{character: (Motion, times)}``: the composed animation sampled at every authored
    time (``times`` (T,) float64 time codes; the augment layers may author fractional ones)."""
    fps = stage.GetTimeCodesPerSecond()
    animations = {}
    for name in bodies:
        rotations, root, times = read_animation(stage, name)
        checks_attribute = stage.GetPrimAtPath(f"/Shot/Orders/{name}").GetAttribute("crafter:motionChecks")
        checks = [json.loads(line) for line in (checks_attribute.Get() or [])] if checks_attribute else []
        animations[name] = (Motion(fps=fps, root_translation=root, joint_rotations=rotations, checks=checks), times)
    return animations


def stage_motions(stage: Usd.Stage, bodies: dict) -> dict:
    """Return ``{character: Motion}`` sampled at every authored time of the composed stage."""
    return {name: motion for name, (motion, _) in stage_animations(stage, bodies).items()}
