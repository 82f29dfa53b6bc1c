"""Calibrate the label-matching threshold (``pipeline.text.embed.LABEL_THRESHOLD``) on its own set.

    .venv/bin/python bench/labels.py        # the threshold this set gives, its plateau, JSON on stdout

The set (``bench/scenarios/label_calibration.py``) is not the tests' set. Goal: the committed
threshold lies inside the calibrated plateau of best accuracy.
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.scenarios.goals import finish  # noqa: E402
from bench.scenarios.label_calibration import LABELS, calibrate  # noqa: E402
from pipeline.text.embed import LABEL_THRESHOLD, best_label  # noqa: E402


def main() -> int:
    result = calibrate(lambda phrase: best_label(phrase, LABELS, threshold=0.0))
    low, high = result["plateau"]
    print(json.dumps({"committed": LABEL_THRESHOLD, **result}, indent=1))
    return finish({"committed_threshold_inside_plateau": low <= LABEL_THRESHOLD <= high})


if __name__ == "__main__":
    sys.exit(main())
