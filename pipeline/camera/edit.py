"""The edit: which framing is live when, from the orders (cuts on action, no short shots).

Coverage follows who acts. The shot opens on the wide master; every order start, and every
moment a character comes into sight (an entrance), is a cut candidate, and the beat it opens
goes to the two-shot of a pair whose interaction covers most of it, else the single of the one
character who started acting in sight (one waiting out of sight to enter is not acting yet),
else the wide. A shot shorter than the minimum is merged into the previous one (its cut is
dropped), unless it is a two-shot, which then takes over the previous shot; equal
neighbours are joined; a merged shot whose framing's characters are not all in sight where it opens
is the wide (the opening's short wide before an entrance stays the wide, not the single of one still
beyond the door). An entrance is seen: a short shot opened by someone coming into sight
keeps its cut and takes in the next shot instead, framing both characters if the next one
follows another (their two-shot when they interact, else the wide).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_SHOT_SECONDS = 2.0
WIDE = "Wide"


@dataclass(frozen=True)
class Framing:
    """A camera role: ``kind`` in {"wide", "single", "two"} and the characters it frames."""

    kind: str
    subjects: tuple[str, ...]

    @property
    def name(self) -> str:
        """Return the camera prim name under ``/Shot/Cameras``."""
        if self.kind == "wide":
            return WIDE
        prefix = "Single" if self.kind == "single" else "TwoShot"
        return "_".join((prefix,) + self.subjects)


@dataclass(frozen=True)
class Interaction:
    """Two characters interacting over frames ``[start, end]`` (both in their interact order)."""

    pair: tuple[str, str]
    start: int
    end: int


@dataclass(frozen=True)
class Shot:
    """One shot of the edit: ``framing`` live over frames ``[start, end]``."""

    framing: Framing
    start: int
    end: int

    @property
    def frames(self) -> int:
        """Return the shot's length in frames."""
        return self.end - self.start + 1


def interactions(characters: dict) -> list[Interaction]:
    """Return every pair's joint interaction windows, ordered by start frame.

    Parameters
    ----------
    characters : dict of str to list of dict
        ``read_orders(stage)["characters"]``: rows with kind, partner, startFrame, endFrame.
    """
    found = set()
    for name, rows in characters.items():
        for row in rows:
            partner = row["partner"]
            if row["kind"] != "interact" or partner not in characters:
                continue
            for other in characters[partner]:
                if other["kind"] == "interact" and other["partner"] == name:
                    start = max(row["startFrame"], other["startFrame"])
                    end = min(row["endFrame"], other["endFrame"])
                    if start <= end:
                        order = tuple(n for n in characters if n in (name, partner))
                        found.add(Interaction(order, start, end))
    return sorted(found, key=lambda i: (i.start, i.pair))


def _beat_framing(start: int, end: int, starters: list[str], windows: list[Interaction]) -> Framing:
    for window in windows:
        overlap = min(end, window.end) - max(start, window.start) + 1
        if overlap * 2 >= end - start + 1:
            return Framing("two", window.pair)
    if len(starters) == 1:
        return Framing("single", (starters[0],))
    return Framing("wide", ())


def _both(first: Framing, second: Framing, windows: list[Interaction]) -> Framing:
    """Return the framing of two merged beats: a two-shot wins, two singles of different
    characters become their pair's two-shot (if they interact) or the wide."""
    if "two" in (first.kind, second.kind):
        return first if first.kind == "two" else second
    if first.kind == second.kind == "single" and first != second:
        pair = set(first.subjects + second.subjects)
        return next((Framing("two", w.pair) for w in windows if set(w.pair) == pair), Framing("wide", ()))
    return second if first.kind == "wide" else first


def _join_equal(shots: list[Shot]) -> list[Shot]:
    joined: list[Shot] = []
    for shot in shots:
        if joined and joined[-1].framing == shot.framing:
            joined[-1] = Shot(shot.framing, joined[-1].start, shot.end)
        else:
            joined.append(shot)
    return joined


def plan_edit(characters: dict, frames: int, fps: float, visible: dict | None = None) -> list[Shot]:
    """Return the edit: contiguous shots covering frames ``0..frames-1``.

    Parameters
    ----------
    characters : dict of str to list of dict
        ``read_orders(stage)["characters"]``.
    frames : int
    fps : float
    visible : dict of str to (frames,) bool, optional
        Per character of ``characters``, the frames it is in sight (default: always).

    Returns
    -------
    list of Shot
        Each at least ``MIN_SHOT_SECONDS`` long unless the whole shot is shorter.
    """
    windows = interactions(characters)
    starts: dict[int, list[str]] = {}
    for name, rows in characters.items():
        for row in rows:
            start = int(row["startFrame"])
            if 0 < start < frames:
                starters = starts.setdefault(start, [])
                if visible is None or visible[name][start]:
                    starters.append(name)
    entrances = set()
    for name, seen in (visible or {}).items():
        for start in np.flatnonzero(np.diff(np.asarray(seen[:frames], dtype=np.int8)) == 1) + 1:
            starts.setdefault(int(start), []).append(name)
            entrances.add(int(start))
    for window in windows:
        starts.setdefault(window.start, [])
    cuts = [0] + sorted(starts) + [frames]
    shots = [Shot(Framing("wide", ()), 0, cuts[1] - 1)]
    for start, end in zip(cuts[1:-1], cuts[2:]):
        shots.append(Shot(_beat_framing(start, end - 1, starts[start], windows), start, end - 1))
    shots = _join_equal(shots)
    shortest = max(1, round(MIN_SHOT_SECONDS * fps))
    while len(shots) > 1:
        index = min(range(len(shots)), key=lambda i: (shots[i].frames, i))
        if shots[index].frames >= shortest:
            break
        # A cut that comes too soon is dropped: the previous shot runs on, unless the
        # short shot is a two-shot, which then starts at the earlier cut, or an entrance,
        # whose cut stays and the next one goes.
        forward = shots[index].start in entrances and index + 1 < len(shots)
        other = index + 1 if forward or index == 0 else index - 1
        low, high = sorted((index, other))
        keep = shots[index] if shots[index].framing.kind == "two" != shots[other].framing.kind else shots[other]
        framing = _both(shots[low].framing, shots[high].framing, windows) if forward else keep.framing
        if visible is not None and not all(visible[name][shots[low].start] for name in framing.subjects):
            framing = Framing("wide", ())  # not a single of one still out of sight where the shot opens
        shots[low:high + 1] = [Shot(framing, shots[low].start, shots[high].end)]
        shots = _join_equal(shots)
    return shots


def framings(characters: dict) -> list[Framing]:
    """Return the camera roles to author: the wide, every character's single and the
    two-shot of every interacting pair, whether or not the edit uses them (a user may)."""
    roles = [Framing("wide", ())] + [Framing("single", (name,)) for name in characters]
    return roles + sorted({Framing("two", w.pair) for w in interactions(characters)}, key=lambda f: f.subjects)
