"""The bracket syntax (and so the LLM backend's replies) can say every order kind of the contract."""

from dataclasses import replace

import numpy as np
import pytest

from pipeline.errors import OrderError
from pipeline.plot.brackets import format_orders, parse_orders
from pipeline.plot.labels import SceneLabels
from pipeline.plot.module import make_orders
from pipeline.plot.orders import Order
from pipeline.plot.validate import check_valid, validate_and_repair

LABELS = SceneLabels({"sofa": ["Sofa"], "tv": ["TV"], "door": ["Door"], "window": ["Window"], "bed": ["Bed"]})
SLAP = "one person slaps the other."


def test_every_kind_and_field_reads():
    orders = parse_orders(
        "Jack: [START sit on sofa | stand from sofa | HHI slap actor with Amy: " + SLAP
        + " | ACT point at tv | ACT ?: juggles three balls | window | STAY hold]\n"
        "Amy: [START stand at door | HHI slap receiver with Jack: " + SLAP
        + " | ACT nod (after Jack 2) | ACT clap (with Jack 4) | LEAVE]",
        LABELS,
    )
    jack, amy = orders.characters["Jack"], orders.characters["Amy"]
    assert jack == [
        Order("start", "sofa", pose="sit"), Order("stand", "sofa"),
        Order("interact", None, SLAP, "Amy", role="actor", action="slap"),
        Order("act", "tv", action="point"), Order("act", None, "juggles three balls"),
        Order("walk", "window"), Order("stay", hold=True),
    ]
    assert amy[0] == Order("start", "door", pose="stand")
    assert amy[1].role == "receiver" and amy[1].partner == "Jack"
    assert amy[2] == Order("act", action="nod", after=(("Jack", 2),))
    assert amy[3] == Order("act", action="clap", together=(("Jack", 4),))
    assert amy[4] == Order("leave", "door")  # LEAVE alone: through the door
    assert orders.repairs == []
    assert check_valid(validate_and_repair(orders, LABELS, use_embedding=False), LABELS) == []


def test_paper_syntax_unchanged():
    orders = parse_orders("Amy: [None | sofa | sit | HHI: the two people hug each other.]", LABELS)
    assert orders.characters["Amy"] == [Order("walk"), Order("walk", "sofa"), Order("sit", "sofa"),
                                        Order("interact", None, "the two people hug each other.")]
    assert format_orders(orders) == "Amy: [None | sofa | sit | HHI: the two people hug each other.]\n"


@pytest.mark.parametrize("plot", [
    "Jack sits on the sofa. Amy walks in from the door and they hug.",
    "Amy walks in. She waves at Jack and he waves back.",
    "Jack juggles in front of the TV while Amy claps.",
    "Jack is asleep on the bed. Amy stands by the window the whole time, then she leaves.",
    "Tom slaps Jack. Jack slaps him back and storms out.",
    "Amy rushes in and sits on the sofa. Jack strolls to the window, then he tiptoes out.",
])
def test_parser_orders_round_trip(plot, scenes):
    """Validated parser orders written in brackets read back (and validate) to the same orders."""
    labels = scenes["bedroom" if "bed" in plot else "living_room"]
    orders = make_orders(plot, {}, "offline", None, labels, np.random.default_rng(0))
    text = format_orders(orders)
    again = validate_and_repair(parse_orders(text, labels), labels)
    # the plot sentence an order came from is the parser's note, not part of the bracket syntax
    assert again.characters == {name: [replace(o, sentence=None) for o in rows]
                                for name, rows in orders.characters.items()}, text
    kinds = {order.kind for rows in orders.characters.values() for order in rows}
    assert kinds - {"walk", "sit", "lie", "stand", "interact"}, "the plot should need the extended syntax"


@pytest.mark.parametrize("element, words", [
    ("ACT juggle", "no action of the library"),
    ("HHI smooch actor: one person kisses the other.", "no interaction of the library"),
    ("START on sofa", "needs a pose"),
    ("ACT ?", "needs the writer's words"),
    ("HHI hug mutual", "needs its text"),
    ("ACT nod (after Jack)", "cannot read the timing"),
    ("door (pace fast)", "cannot read the pace"),
    ("STAY forever", "'forever' is not expected"),
])
def test_unreadable_elements_name_the_element(element, words):
    with pytest.raises(OrderError) as error:
        parse_orders(f"Amy: [None | {element}]", LABELS)
    message = str(error.value)
    assert words in message and "orders/Amy element 1" in message and "\n" not in message
