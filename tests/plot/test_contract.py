"""The issue-13 orders contract: roles, actions, opening states, holds and timing survive
validation, the orders layer and ``read_orders``; padding is the shot's choice."""

from pxr import Usd

from pipeline.plot.module import order_path, orders_layer, read_orders
from pipeline.plot.orders import Order, OrderSet
from pipeline.plot.validate import check_valid, validate_and_repair
from pipeline.shot import Shot


def _slap(scenes):
    jack = [Order("start", "sofa", pose="sit"), Order("interact", None, "one person slaps the other.", "Amy",
                                                     role="actor", action="slap")]
    amy = [Order("start", "door", pose="stand", sentence=0), Order("walk", "sofa", pace=1.5, sentence=0),
           Order("interact", None, "one person slaps the other.", "Jack", role="receiver", action="slap",
                 after=(("Jack", 0),)),
           Order("act", None, "proposes", action=None, after=(("Jack", 1),)), Order("stay", hold=True)]
    return OrderSet({"Jack": jack, "Amy": amy}, plot="Jack slaps Amy.", genders={"Jack": "male", "Amy": "female"})


def test_json_round_trip():
    order = Order("interact", None, "x", "Amy", "actor", "slap", after=(("Amy", 1),), together=(("Tom", 0),))
    row = order.to_json()
    assert set(row) == {"kind", "target", "target_path", "text", "partner", "role", "action", "pose", "hold",
                        "after", "together", "pace", "sentence"}
    assert row["after"] == [["Amy", 1]] and Order.from_json(row) == order
    walk = Order("walk", "door", pace=2.0, sentence=3)
    assert Order.from_json(walk.to_json()) == walk and walk.to_json()["pace"] == 2.0


def test_validation_keeps_the_new_fields_and_retimes(scenes):
    labels = scenes["living_room"]
    orders = validate_and_repair(_slap(scenes), labels, pad="none")
    jack, amy = orders.characters["Jack"], orders.characters["Amy"]
    # a stand is inserted between sitting at the start and the slap
    assert [o.kind for o in jack] == ["start", "stand", "interact"]
    assert jack[2].role == "actor" and jack[2].action == "slap" and amy[2].role == "receiver"
    # Amy's timing on Jack's slap follows it to index 2 after the inserted stand
    assert amy[3] == Order("act", None, "proposes", after=(("Jack", 2),))
    assert amy[4].hold and check_valid(orders, labels, pad="none") == []
    assert not any(r.rule in ("walk-before-interact", "pad-short-list") for r in orders.repairs)


def test_padding_only_when_upstream(scenes):
    labels = scenes["living_room"]
    alone = OrderSet({"Jack": [Order("walk", "sofa")], "Amy": []}, genders={"Jack": "male", "Amy": "female"})
    none = validate_and_repair(alone, labels, pad="none")
    assert none.characters == {"Jack": [Order("walk", "sofa")], "Amy": [Order("stay", hold=True)]}
    upstream = validate_and_repair(alone, labels, pad="upstream")
    assert len(upstream.characters["Jack"]) == 3 and upstream.characters["Amy"] == [Order("walk")] * 3


def test_layer_round_trip(scenes):
    orders = validate_and_repair(_slap(scenes), scenes["living_room"], pad="none")
    instances = {name: [None] * len(rows) for name, rows in orders.characters.items()}
    stage = Usd.Stage.Open(orders_layer(orders, instances, "offline"))
    prim = stage.GetPrimAtPath(order_path("Amy", 3))
    assert prim.GetTypeName() == "CrafterOrder" and prim.GetAttribute("crafter:kind").Get() == "act"
    assert prim.GetRelationship("crafter:after").GetTargets() == [order_path("Jack", 2)]
    assert prim.GetAttribute("crafter:sentence").Get() is None  # no sentence gave it: unauthored
    walk = stage.GetPrimAtPath(order_path("Amy", 1))
    assert walk.GetAttribute("crafter:pace").Get() == 1.5 and walk.GetAttribute("crafter:sentence").Get() == 0
    document = read_orders(stage)
    assert document["characters"]["Amy"][1]["pace"] == 1.5 and document["characters"]["Amy"][3]["pace"] is None
    for name, rows in document["characters"].items():
        for row, order in zip(rows, orders.characters[name], strict=True):
            assert Order.from_json({**row, "target": order.target}) == order


def test_shot_params_from_new_and_build(cli, tmp_path):
    shot = tmp_path / "shot.usda"
    assert cli("new", shot, "--plot", "Jack sits on the sofa.")[0] == 0
    assert (Shot(shot).params.pad, Shot(shot).params.allow_closest) == ("none", False)
    assert cli("new", shot, "--force", "--plot", "Jack sits.", "--pad", "upstream", "--closest")[0] == 0
    assert (Shot(shot).params.pad, Shot(shot).params.allow_closest) == ("upstream", True)
    # build's flags author the parameter before building (an unbuildable module list stops it after)
    cli("build", shot, "--pad", "none", "--no-closest", "--only", "nosuchmodule")
    assert (Shot(shot).params.pad, Shot(shot).params.allow_closest) == ("none", False)


def test_parser_action_names_are_the_libraries():
    """The action words live below plot and motion (pipeline.text.actions); their names must be the libraries'."""
    from pipeline.motion.act import ACT_ACTIONS
    from pipeline.motion.interaction_library import LIBRARY
    from pipeline.plot.lexicon import INTERACTION_NOUNS, INTERACTION_TEXTS, INTERACTION_VERBS
    from pipeline.text.actions import ACT_WORDS, INTERACTION_WORDS

    assert set(ACT_WORDS) == set(ACT_ACTIONS)
    assert set(INTERACTION_WORDS) == set(INTERACTION_TEXTS) == {spec.name for spec in LIBRARY}
    assert set(INTERACTION_VERBS.values()) | set(INTERACTION_NOUNS.values()) <= set(INTERACTION_WORDS)


def test_one_closest_action_search():
    """The parser, the motion module and act's errors rank unknown actions with the same function."""
    import pipeline.motion.act as act
    import pipeline.motion.module as motion_module
    import pipeline.plot.parser as parser
    from pipeline.text import actions

    assert act.closest_actions is actions.closest_actions
    assert motion_module.closest_actions is actions.closest_actions
    assert parser.closest_actions is actions.closest_actions


def test_closest_actions_rank_meaning_and_spelling():
    from pipeline.text.actions import ACT_WORDS, closest_actions, nearest

    assert closest_actions("shakes his head")[0][0] == "shake_head"
    assert closest_actions("talks on the phone")[0][0] == "phone"
    assert closest_actions("clapp")[0][0] == "clap"  # a typo: the spelling ratio
    ranked = closest_actions("juggles three oranges", 5)
    assert len(ranked) == 5 and {name for name, _ in ranked} <= set(ACT_WORDS)
    assert [score for _, score in ranked] == sorted((score for _, score in ranked), reverse=True)
    # a name with several phrases scores its best one, once
    rows = [("hug", "hug each other"), ("hug", "embrace"), ("kick", "kick someone")]
    assert [name for name, _ in nearest("they embrace", rows, 3)] == ["hug", "kick"]
