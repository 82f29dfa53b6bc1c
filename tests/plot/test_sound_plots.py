"""The sound-plot generator (tests/plot/sound_plots.py): deterministic, well formed, and the parser neither
raises nor makes invalid orders on what it writes, and misses few of its checks."""

import json

from pipeline.plot.fidelity import check_problem
from sound_plots import STYLES, generate, run


def test_generation_is_deterministic_and_checks_are_well_formed():
    for seed in range(200):
        case = generate(seed)
        assert case == generate(seed)
        assert case["style"] in STYLES and case["checks"]
        assert all(check_problem(check) is None for check in case["checks"]), json.dumps(case)
        assert all(check["who"] in case["cast"] for check in case["checks"])
    assert len({generate(seed)["plot"] for seed in range(200)}) == 200


def test_the_parser_stands_up_to_sound_plots(nlp):
    result = run(150, seed=7000)
    assert result["raised"] == [] and result["invalid"] == []
    passed = sum(p for p, _ in result["by_type"].values())
    total = sum(t for _, t in result["by_type"].values())
    assert passed >= 0.95 * total, result["misses"][:5]
