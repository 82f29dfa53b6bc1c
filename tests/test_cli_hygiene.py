"""Bounded inputs (exit 2 naming the limit and its variable) and a quiet end when stdout closes."""
import subprocess
import sys

import pytest

from tests.conftest import QUICK_PLOT, one_error_line


def test_a_huge_plot_is_refused_and_the_limit_can_be_raised(cli, tmp_path, monkeypatch):
    plot_file = tmp_path / "plot.txt"
    plot_file.write_text("Jack walks to the window and looks outside for a while. " * 2300)  # 131 kB
    code, _, err = cli("new", tmp_path / "shot.usda", "--plot-file", plot_file, "--cast", "Jack:male")
    assert code == 2 and one_error_line(err, "crafter_max_plot_characters=")
    assert "over the limit of 20,000" in err
    assert not (tmp_path / "shot.usda").exists()
    monkeypatch.setenv("CRAFTER_MAX_PLOT_CHARACTERS", "200000")
    assert cli("new", tmp_path / "shot.usda", "--plot-file", plot_file, "--cast", "Jack:male")[0] == 0


def test_too_many_characters_and_a_huge_image_are_refused(cli, tmp_path):
    cast = ",".join(f"C{index}:male" for index in range(13))
    code, _, err = cli("new", tmp_path / "many.usda", "--plot", QUICK_PLOT, "--cast", cast)
    assert code == 2 and one_error_line(err, "crafter_max_characters=13")
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--plot", QUICK_PLOT, "--cast", "Jack:male")[0] == 0
    code, _, err = cli("render", shot, "--res", "16000x9000")
    assert code == 2 and one_error_line(err, "--res: 16,000 pixels")


def test_build_limits_stop_the_module_that_meets_them(cli, tmp_path, monkeypatch):
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--scene", "bedroom", "--plot", "Jack walks to the window. Then Jack walks to the door.",
               "--cast", "Jack:male")[0] == 0
    for variable, value, fragment, built in (
            ("CRAFTER_MAX_SCENE_TRIANGLES", "100", "triangles in a scene", ()),
            ("CRAFTER_MAX_ORDERS_PER_CHARACTER", "1", "orders of one character", ("scene", "lights")),
            ("CRAFTER_MAX_FRAMES", "10", "frames in a shot", ("scene", "lights", "orders", "cast"))):
        with monkeypatch.context() as patch:
            patch.setenv(variable, value)
            code, _, err = cli("build", shot)
        assert code == 2 and one_error_line(err, fragment) and f"{variable}=" in err, err
        assert sorted(p.stem for p in shot.with_name("shot.layers").glob("*.usda")) == sorted(built)


@pytest.mark.parametrize("verb", [["layers", "{shot}", "--json"], ["diff", "{shot}", "{shot}", "--json"]])
def test_closed_stdout_ends_quietly(cli, tmp_path, verb):
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--plot", QUICK_PLOT, "--cast", "Jack:male")[0] == 0
    process = subprocess.Popen([sys.executable, "-m", "pipeline.cli"] + [a.format(shot=shot) for a in verb],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader is gone before the command writes a byte
    _, err = process.communicate()
    assert process.returncode == 141
    assert b"Traceback" not in err and b"BrokenPipe" not in err, err.decode()
