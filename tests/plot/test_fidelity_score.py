"""The key-action scorer: right orders pass, deliberately wrong ones fail (no spaCy, no parser)."""

from pathlib import Path

import pytest

from pipeline.plot.fidelity import check_passes, check_problem, load_checks, score_case, summarise

HERE = Path(__file__).parent


def order(kind, target=None, **keys):
    """Return one orders-JSON row with every contract key (None/empty unless given)."""
    row = {"kind": kind, "target": target, "target_path": None, "text": None, "partner": None, "role": None,
           "action": None, "pose": None, "hold": False, "after": [], "together": []}
    row.update(keys)
    return row


def doc(**characters):
    return {"characters": characters, "repairs": []}


def slap(actor_role="actor", receiver_role="receiver", action="slap"):
    return doc(Jack=[order("start", "sofa", pose="stand"),
                     order("interact", text="slaps", partner="Amy", role=actor_role, action=action)],
               Amy=[order("start", "door", pose="stand"),
                    order("interact", text="slaps", partner="Jack", role=receiver_role, action=action)])


SLAP = {"who": "Jack", "does": "slap", "to": "Amy"}


def test_one_way_interaction_right_actor_passes():
    assert check_passes(SLAP, slap())


@pytest.mark.parametrize("document", [
    slap("receiver", "actor"),             # actor and receiver swapped
    slap("mutual", "mutual"),              # one-way played as symmetric
    slap(action="push"),                   # another interaction
    slap(action=None),                     # reported as unknown
], ids=["swapped", "mutual", "wrong-action", "no-action"])
def test_one_way_interaction_wrong_fails(document):
    assert not check_passes(SLAP, document)


def test_missing_contract_keys_fail():
    bare = doc(Jack=[{"kind": "interact", "text": "slaps", "partner": "Amy"}],
               Amy=[{"kind": "interact", "text": "slaps", "partner": "Jack"}])
    assert not check_passes(SLAP, bare)
    assert not check_passes({"who": "Jack", "unknown": "slap"}, bare)
    assert not check_passes(SLAP, None)


def test_kiss_played_as_hug_fails():
    kiss = {"who": "Mia", "does": "kiss", "to": "Tom"}
    hug = doc(Mia=[order("interact", partner="Tom", role="actor", action="hug")],
              Tom=[order("interact", partner="Mia", role="receiver", action="hug")])
    right = doc(Mia=[order("interact", partner="Tom", role="actor", action="kiss")],
                Tom=[order("interact", partner="Mia", role="receiver", action="kiss")])
    assert check_passes(kiss, right) and not check_passes(kiss, hug)


def test_symmetric_interaction_needs_both_sides():
    hug = {"who": "Amy", "does": "hug", "with": "Jack"}
    both = doc(Amy=[order("interact", partner="Jack", role="mutual", action="hug")],
               Jack=[order("interact", partner="Amy", role="mutual", action="hug")])
    one = doc(Amy=[order("interact", partner="Jack", role="mutual", action="hug")], Jack=[order("stay")])
    assert check_passes(hug, both) and not check_passes(hug, one)


def test_entrance_starts_at_the_door_not_walks_to_it():
    check = {"who": "Amy", "starts": "door"}
    right = doc(Amy=[order("start", "door", pose="stand"), order("walk", "sofa"), order("sit", "sofa")])
    walks_to_door = doc(Amy=[order("walk", "door"), order("walk", "sofa"), order("sit", "sofa")])
    assert check_passes(check, right) and not check_passes(check, walks_to_door)
    assert check_passes({"who": "Amy", "visits": ["door", "sofa"]}, right)
    assert not check_passes({"who": "Amy", "visits": ["sofa", "door"]}, right)


def test_opening_pose_is_checked():
    check = {"who": "Jack", "starts": "bed", "pose": "lie"}
    assert check_passes(check, doc(Jack=[order("start", "bed", pose="lie")]))
    assert not check_passes(check, doc(Jack=[order("start", "bed", pose="sit")]))


def test_sit_on_a_label():
    check = {"who": "Amy", "does": "sit", "on": "sofa"}
    assert check_passes(check, doc(Amy=[order("start", None, pose="stand"), order("walk", "sofa"),
                                        order("sit", "sofa")]))
    assert check_passes(check, doc(Amy=[order("start", "sofa", pose="sit")]))
    assert not check_passes(check, doc(Amy=[order("walk", "armchair"), order("sit", "armchair")]))


def test_stay_the_whole_shot():
    check = {"who": "Jack", "stays": "window", "whole_shot": True}
    assert check_passes(check, doc(Jack=[order("start", "window", pose="stand"), order("stay", hold=True)]))
    assert not check_passes(check, doc(Jack=[order("start", "window", pose="stand"), order("stay")]))
    assert not check_passes(check, doc(Jack=[order("start", "door", pose="stand"), order("walk", "sofa"),
                                             order("stay", hold=True)]))


def test_leave_must_end_the_list():
    check = {"who": "Ian", "leaves": "door"}
    assert check_passes(check, doc(Ian=[order("start", "counter", pose="stand"), order("leave", "door")]))
    assert not check_passes(check, doc(Ian=[order("leave", "door"), order("walk", "counter")]))
    assert not check_passes(check, doc(Ian=[order("walk", "door")]))


def test_unknown_action_is_reported_not_replaced():
    check = {"who": "Jack", "unknown": "propos"}
    kept = doc(Jack=[order("act", action="kneel", text="kneels"),
                     order("interact", partner="Amy", role="actor", action=None, text="proposes to")])
    replaced = doc(Jack=[order("act", action="kneel", text="kneels"),
                         order("interact", partner="Amy", role="actor", action="push", text="proposes to")])
    dropped = doc(Jack=[order("act", action="kneel", text="kneels")])
    assert check_passes(check, kept)
    assert not check_passes(check, replaced) and not check_passes(check, dropped)


WAVE_BACK = {"who": "Jack", "does": "wave", "to": "Amy", "after": {"who": "Amy", "does": "wave", "to": "Jack"}}


def waves(jack_links: dict) -> dict:
    return doc(Amy=[order("start", "door", pose="stand"),
                    order("interact", partner="Jack", role="actor", action="wave"),
                    order("interact", partner="Jack", role="receiver", action="wave")],
               Jack=[order("start", "sofa", pose="stand"),
                     order("interact", partner="Amy", role="receiver", action="wave"),
                     order("interact", partner="Amy", role="actor", action="wave", **jack_links)])


def test_reply_after_the_act_it_answers():
    assert check_passes(WAVE_BACK, waves({"after": [["Amy", 1]]}))
    # through Jack's own earlier order, which waits for Amy's wave
    chained = waves({})
    chained["characters"]["Jack"][1]["after"] = [["Amy", 1]]
    assert check_passes(WAVE_BACK, chained)
    # unlinked, but Jack's own order before the reply is his side of Amy's wave: one clip, one end
    assert check_passes(WAVE_BACK, waves({}))


def waves_reply_first(jack_links: dict) -> dict:
    """Jack's wave comes first in both timelines; Amy's wave (to Jack) only after it."""
    return doc(Amy=[order("start", "door", pose="stand"),
                    order("interact", partner="Jack", role="receiver", action="wave"),
                    order("interact", partner="Jack", role="actor", action="wave")],
               Jack=[order("start", "sofa", pose="stand"),
                     order("interact", partner="Amy", role="actor", action="wave", **jack_links),
                     order("interact", partner="Amy", role="receiver", action="wave")])


@pytest.mark.parametrize("links", [{}, {"together": [["Amy", 2]]}, {"after": [["Amy", 0]]}],
                         ids=["unlinked", "together-not-after", "after-an-earlier-order"])
def test_reply_not_ordered_fails(links):
    assert not check_passes(WAVE_BACK, waves_reply_first(links))


def test_an_interaction_ends_for_both_sides():
    """An order after one side of an interaction is after the other side (the pair is one clip)."""
    from pipeline.plot.fidelity import ends_before, interaction_partner

    document = slap()
    document["characters"]["Amy"].append(order("leave", "door"))
    assert interaction_partner(document, ("Amy", 1)) == ("Jack", 1)
    assert ("Jack", 1) in ends_before(document, ("Amy", 2))
    assert interaction_partner(document, ("Amy", 0)) is None
    check = {"who": "Amy", "leaves": "door", "after": SLAP}
    assert check_passes(check, document)
    document["characters"]["Amy"].insert(1, document["characters"]["Amy"].pop())  # leaves before the slap
    assert not check_passes(check, document)


def test_while_needs_a_shared_start():
    check = {"who": "Amy", "does": "clap", "while": {"who": "Jack", "unknown": "juggl"}}
    jack = [order("start", "tv", pose="stand"), order("act", action=None, text="juggles")]
    together = doc(Jack=jack, Amy=[order("start", "sofa", pose="stand"),
                                   order("act", action="clap", together=[["Jack", 1]])])
    after = doc(Jack=jack, Amy=[order("start", "sofa", pose="stand"), order("act", action="clap", after=[["Jack", 1]])])
    assert check_passes(check, together) and not check_passes(check, after)


def test_summary_counts_per_type():
    case = {"checks": [SLAP, {"who": "Amy", "starts": "door"}, {"who": "Amy", "starts": "sofa"}]}
    summary = summarise(score_case(case, slap()))
    assert (summary["passed"], summary["total"]) == (2, 3)
    assert summary["by_type"]["starts"] == {"passed": 1, "total": 2, "rate": 0.5}


def test_malformed_checks_are_refused():
    assert check_problem({"who": "Amy", "starts": "door", "after": {"who": "Jack", "does": "nod"}})
    assert check_problem({"who": "Amy", "does": "hug", "to": "Jack", "with": "Jack"})
    assert check_problem({"does": "nod"})


def test_sets_are_well_formed_and_disjoint():
    heldout = load_checks(HERE / "heldout" / "plots.json")
    dev = load_checks(HERE / "dev" / "plots.json")
    assert len(heldout) >= 64 and len(dev) >= 40
    assert not {case["plot"] for case in heldout} & {case["plot"] for case in dev}


@pytest.mark.parametrize("pace, fast, slow, ordinary", [
    (1.5, True, False, False), (0.5, False, True, False), (None, False, False, True), (1.0, False, False, True)])
def test_walking_speed_words(pace, fast, slow, ordinary):
    walked = doc(Tom=[order("start", "door", pose="stand"), order("walk", "window", pace=pace)])
    for word, expected in (("fast", fast), ("slow", slow), ("ordinary", ordinary)):
        assert check_passes({"who": "Tom", "goes": "window", "pace": word}, walked) is expected
    unpaced = doc(Tom=[order("walk", "window")])  # a row without the pace key fails any pace check
    assert not check_passes({"who": "Tom", "goes": "window", "pace": "ordinary"}, unpaced)


def test_pace_and_unknown_keys_are_checked():
    assert check_problem({"who": "Tom", "goes": "window", "pace": "quick"})
    assert check_problem({"who": "Tom", "does": "nod", "pace": "fast"})
    assert check_problem({"who": "Tom", "goes": "window", "speed": "fast"})
    assert not check_problem({"who": "Tom", "leaves": "door", "pace": "fast"})
