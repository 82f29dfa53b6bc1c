"""bench/render_vs_cycles.py's own logic, without renderers: the reference cache and steady-state times."""
from pathlib import Path

from bench.render_vs_cycles import cached, steady


def test_cached_renders_a_reference_once(tmp_path):
    calls = []

    def render(path: Path) -> None:
        calls.append(path)
        path.write_bytes(b"exr")

    target = tmp_path / "cache" / "ours.0040.16spp.key.exr"
    assert cached(target, "a reference", render) == target
    assert cached(target, "a reference", render) == target
    assert calls == [target] and target.read_bytes() == b"exr"


def test_steady_state_leaves_the_first_frame_out():
    frames = [{"seconds": 40.0}, {"seconds": 5.0}, {"seconds": 7.0}, {"seconds": 6.0}]
    assert steady(frames, "seconds") == 6.0
