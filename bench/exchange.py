"""Time of `crafter-stage export` per format on a ~30 s two-character shot, and each round trip.

    .venv/bin/python bench/exchange.py            # JSON on stdout

Builds a living-room shot whose plot keeps Jack and Amy busy for at least 30 s (40 s
with the motion of December 2026; ``shot_s`` says) in a temporary folder, exports the whole cast to FBX, GLB, BVH and
USDZ (FBX, GLB and USDZ also ``--with-scene``: the room and the cameras), and re-imports
each export with its third-party readers (:mod:`pipeline.exchange.verify`): the largest
joint error over every 10th frame, in millimetres. The acceptance bounds are 60 s per
export and 1 mm. Beside each wall time: the CPU seconds it took (this process and its
Blender and Node children), which a busy machine does not inflate, and the load average.
Exits 1 when an export misses a bound.
"""
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.scenarios.goals import finish  # noqa: E402
from pipeline.cli import main as crafter_stage  # noqa: E402
from pipeline.exchange.export import FORMATS, export_shot  # noqa: E402
from pipeline.exchange.verify import roundtrip  # noqa: E402

#: Both characters busy for at least 30 s, ending in a handshake.
PLOT = ("Jack walks to the bookcase. Jack sits on the sofa. Amy walks to the window. Amy walks to the armchair. "
        "Amy sits on the armchair. Amy stands up. Amy walks to the bookcase. Amy walks to the window. "
        "Jack stands up. Jack walks to the window. Jack walks to the bookcase. Jack and Amy shake hands.")

#: the issue's acceptance bounds: seconds per export, joint error of a round trip
EXPORT_LIMIT_S = 60.0
ROUNDTRIP_LIMIT_MM = 1.0


def _cpu_seconds() -> float:
    """Return the CPU time of this process and its finished children (Blender, Node), seconds."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="crafter-bench-exchange-") as folder:
        shot = Path(folder) / "shot.usda"
        assert crafter_stage(["new", str(shot), "--scene", "living_room", "--plot", PLOT,
                              "--cast", "Jack:male,Amy:female"]) == 0
        assert crafter_stage(["build", str(shot)]) == 0
        rows = {}
        runs = [(format, False) for format in FORMATS] + [(format, True) for format in FORMATS if format != "bvh"]
        for format, with_scene in runs:
            load = os.getloadavg()[0]
            cpu_before = _cpu_seconds()
            started = time.perf_counter()
            result = export_shot(shot, format, to=Path(folder) / ("bvh" if format == "bvh" else f"shot.{format}"),
                                 with_scene=with_scene)
            seconds = time.perf_counter() - started
            cpu = _cpu_seconds() - cpu_before
            fps = result["fps"]
            report = roundtrip(result)
            rows[format + (" --with-scene" if with_scene else "")] = {
                "export_s": round(seconds, 2), "cpu_s": round(cpu, 2), "load_average_1min": round(load, 1),
                "frames": result["frames"], "characters": result["characters"],
                "bytes": sum(Path(f).stat().st_size for f in result["files"]),
                "validation_errors": len(result.get("validation", {}).get("errors", [])),
                "roundtrip_mm": {reader: round(row["max_error_m"] * 1000, 4)
                                 for reader, row in report.items() if reader != "ok"},
                "ok": report["ok"]}
    first, last = rows["bvh"]["frames"]
    json.dump({"shot": "living room, Jack and Amy", "shot_s": round((last - first + 1) / fps, 2),
               "cores": os.cpu_count(), "exports": rows}, sys.stdout, indent=2)
    sys.stdout.write("\n")
    goals = {}
    for name, row in rows.items():
        goals[f"{name} export <= {EXPORT_LIMIT_S:.0f} s"] = row["export_s"] <= EXPORT_LIMIT_S
        goals[f"{name} round trip <= {ROUNDTRIP_LIMIT_MM} mm"] = row["ok"] and all(
            error <= ROUNDTRIP_LIMIT_MM for error in row["roundtrip_mm"].values())
        goals[f"{name} valid"] = row["validation_errors"] == 0
    return finish(goals)


if __name__ == "__main__":
    sys.exit(main())
