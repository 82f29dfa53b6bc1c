"""The goals a benchmark prints, and the exit status that says whether it met them all.

``make bench`` runs every ``bench/*.py`` and fails when any of them exits non-zero.
"""
import sys


def finish(goals: dict[str, bool]) -> int:
    """Print one line per goal on stderr (met or MISSED); return 0 when all are met, else 1."""
    for name, met in goals.items():
        print(f"goal {name}: {'met' if met else 'MISSED'}", file=sys.stderr)
    return 0 if all(goals.values()) else 1
