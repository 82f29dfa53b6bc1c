"""The orders module through the graph and the `crafter-stage orders` command."""
import json

import pytest
from pxr import Sdf, Usd

from tests.conftest import PAPER_PLOT as PLOT, composed_without, copy_shot, one_error_line, subtree



@pytest.fixture
def jack_and_amy(paper_shot):
    return paper_shot


def _kinds(rows):
    return [(r["kind"], r["target"]) for r in rows]


def test_paper_plot_becomes_orders(jack_and_amy, cli):
    code, out, _ = cli("orders", jack_and_amy, "--json")
    document = json.loads(out)
    assert code == 0
    jack, amy = document["characters"]["Jack"], document["characters"]["Amy"]
    assert _kinds(jack) == [("walk", "sofa"), ("sit", "sofa"), ("stand", "sofa"), ("interact", None)]
    # issue 13: Amy walks in FROM the door (she starts there) and meets Jack; no walk to the door
    assert _kinds(amy) == [("start", "door"), ("interact", None)] and amy[0]["pose"] == "stand"
    jack_hug, amy_hug = jack[-1], amy[-1]
    assert jack_hug["text"] == amy_hug["text"] and "hug" in jack_hug["text"]
    assert jack_hug["partner"] == "Amy" and amy_hug["partner"] == "Jack"
    assert (jack_hug["action"], jack_hug["role"], amy_hug["role"]) == ("hug", "mutual", "mutual")
    assert jack[0]["target_path"] == "/Shot/Scene/Sofa" and amy[0]["target_path"] == "/Shot/Scene/Door"
    assert document["genders"] == {"Jack": "male", "Amy": "female"}
    assert list(document["characters"]) == ["Jack", "Amy"], "plot order"
    # no random walks padded in (pad none is the default)
    assert not any(r["rule"] in ("walk-before-interact", "pad-short-list") for r in document["repairs"])


def test_orders_layer_is_typed_and_targets_exist(jack_and_amy):
    stage = Usd.Stage.Open(str(jack_and_amy))
    order = stage.GetPrimAtPath("/Shot/Orders/Jack/Order_01")
    assert order.GetTypeName() == "CrafterOrder" and order.GetAttribute("crafter:kind").Get() == "sit"
    target = order.GetRelationship("crafter:target").GetTargets()[0]
    assert stage.GetPrimAtPath(target).GetAttribute("crafter:seatHeight").Get() > 0.3
    layers = [str(p) for p in stage.GetRootLayer().subLayerPaths]
    assert layers[-2:] == ["./shot.layers/orders.usda", "./shot.layers/scene.usda"]


def test_orders_without_a_shot_match_the_built_shot(jack_and_amy, cli):
    _, built, _ = cli("orders", jack_and_amy, "--json")
    code, alone, _ = cli("orders", "--scene", "living_room", "--plot", PLOT, "--cast", "Jack:male,Amy:female",
                         "--json")
    assert code == 0
    for name, rows in json.loads(alone)["characters"].items():
        assert _kinds(rows) == _kinds(json.loads(built)["characters"][name])
        assert [r["target_path"] for r in rows] == [r["target_path"] for r in json.loads(built)["characters"][name]]


def test_muting_orders_shows_the_scene_alone(jack_and_amy):
    stage = composed_without(jack_and_amy, jack_and_amy.with_name("shot.layers") / "orders.usda")
    assert not stage.GetPrimAtPath("/Shot/Orders/Jack/Order_00").IsDefined()
    assert stage.GetPrimAtPath("/Shot/Scene/Sofa")


def test_orders_layer_matches_golden(jack_and_amy, golden):
    layer = Sdf.Layer.OpenAsAnonymous(str(jack_and_amy.with_name("shot.layers") / "orders.usda"))
    golden(subtree(layer, "/Shot/Orders"), "orders_living_room")


def test_bracket_orders_file(built_shots, tmp_path, cli):
    orders = tmp_path / "orders.txt"
    orders.write_text("Jack: [None | sofa | sit | HHI: the two people greet each other by shaking hands.]\n"
                      "Amy: [door | None | HHI: the two people greet each other by shaking hands.]\n")
    shot = copy_shot(built_shots("living_room"), tmp_path / "shot")
    assert cli("new", shot, "--force", "--orders-file", orders, "--cast", "Jack:male,Amy:female")[0] == 0
    code, _, err = cli("build", shot)
    assert code == 0, err
    document = json.loads(cli("orders", shot, "--json")[1])
    jack = _kinds(document["characters"]["Jack"])
    assert ("sit", "sofa") in jack and jack[-1] == ("interact", None)
    assert ("stand", "sofa") in jack, "a stand is inserted between sitting and the handshake"


@pytest.mark.parametrize("plot, fragment", [
    ("The room is quiet. Rain falls outside.", "nobody"),
    ("Jack sits on the grand piano.", "piano"),
])
def test_bad_plots_exit_2_and_leave_no_orders(built_shots, tmp_path, cli, plot, fragment):
    shot = copy_shot(built_shots("living_room"), tmp_path)
    before = (tmp_path / "shot.layers" / "orders.usda").read_bytes()
    assert cli("new", shot, "--force", "--plot", plot)[0] == 0
    code, _, err = cli("build", shot)
    assert code == 2 and one_error_line(err, fragment), err
    # The last good orders layer stays whole; nothing half-written replaces it.
    assert (tmp_path / "shot.layers" / "orders.usda").read_bytes() == before
