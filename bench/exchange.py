"""Time of `crafter-stage export` per format on the demo shot, and each export's round trip.

    .venv/bin/python bench/exchange.py            # JSON on stdout

Builds the demo shot (the paper's plot, two characters, ~29 s at 30 fps) in a temporary
folder, exports the whole cast to FBX, GLB, BVH and USDZ, and re-imports each export with
its third-party readers (:mod:`pipeline.exchange.verify`): the largest joint error over
every 10th frame, in millimetres. The acceptance bounds are 60 s per export and 1 mm.
"""
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pipeline.cli import main as crafter_stage  # noqa: E402
from pipeline.exchange.export import FORMATS, export_shot  # noqa: E402
from pipeline.exchange.verify import roundtrip  # noqa: E402

#: The demo shot of the Makefile.
PLOT = "Jack sits on the sofa. Amy walks in from the door and they hug."


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="crafter-bench-exchange-") as folder:
        shot = Path(folder) / "shot.usda"
        assert crafter_stage(["new", str(shot), "--scene", "living_room", "--plot", PLOT,
                              "--cast", "Jack:male,Amy:female"]) == 0
        assert crafter_stage(["build", str(shot)]) == 0
        rows = {}
        for format in FORMATS:
            started = time.perf_counter()
            result = export_shot(shot, format, to=Path(folder) / ("bvh" if format == "bvh" else f"shot.{format}"))
            seconds = time.perf_counter() - started
            report = roundtrip(result)
            rows[format] = {"export_s": round(seconds, 2),
                            "frames": result["frames"], "characters": result["characters"],
                            "bytes": sum(Path(f).stat().st_size for f in result["files"]),
                            "validation_errors": len(result.get("validation", {}).get("errors", [])),
                            "roundtrip_mm": {reader: round(row["max_error_m"] * 1000, 4)
                                             for reader, row in report.items() if reader != "ok"},
                            "ok": report["ok"]}
    json.dump({"shot": "demo (paper plot, living room, Jack and Amy)", "exports": rows}, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
