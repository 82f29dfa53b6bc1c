"""Bounds on every input a user can make huge, each raised by an environment variable.

A build that would run for hours on a pasted novel or a 50-million-triangle scan stops at
once with one line naming the limit and how to raise it (exit 2), instead of silently
accepting it. ``crafter-stage --help`` and the README list the limits.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from pipeline.errors import CrafterError, LimitError

@dataclass(frozen=True)
class Limit:
    """One bound: its default, what it counts, and the environment variable that raises it."""

    name: str
    default: int
    counts: str

    @property
    def variable(self) -> str:
        """The environment variable that overrides the default, ``CRAFTER_MAX_<NAME>``."""
        return f"CRAFTER_MAX_{self.name.upper()}"

    def value(self) -> int:
        """Return the limit in force: the environment variable's value, else the default."""
        text = os.environ.get(self.variable)
        if text is None:
            return self.default
        try:
            value = int(text)
        except ValueError:
            raise CrafterError(f"is {text!r}; expected a whole number", self.variable) from None
        if value < 1:
            raise CrafterError(f"is {value}; a limit is at least 1", self.variable)
        return value


LIMITS = {limit.name: limit for limit in (
    Limit("plot_characters", 20_000, "characters of plot text"),
    Limit("characters", 12, "characters in a shot"),
    Limit("orders_per_character", 64, "orders of one character"),
    Limit("frames", 18_000, "frames in a shot (10 minutes at 30 fps)"),
    Limit("scene_triangles", 2_000_000, "triangles in a scene"),
    Limit("image_side", 8192, "pixels on either side of a rendered image"),
)}


def check_limit(name: str, count: int, where: str | None = None) -> None:
    """Raise :class:`LimitError` when ``count`` exceeds the limit ``name``.

    Parameters
    ----------
    name : str
        A key of ``LIMITS``.
    count : int
        How many the input has, in the limit's unit.
    where : str, optional
        The file, prim, order or flag the input came from.
    """
    limit = LIMITS[name]
    allowed = limit.value()
    if count > allowed:
        raise LimitError(f"{count:,} {limit.counts} is over the limit of {allowed:,}; "
                         f"raise it with {limit.variable}={count}", where)


def describe_limits() -> str:
    """Return the limits as lines for ``--help``: what each counts, its value and its variable."""
    lines = ["limits (raise one with its environment variable):"]
    for limit in LIMITS.values():
        lines.append(f"  {limit.counts}: {limit.default:,}  ({limit.variable})")
    return "\n".join(lines)
