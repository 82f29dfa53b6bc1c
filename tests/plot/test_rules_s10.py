"""Parser rules of session 10 (issue 13), found by the fresh probes of tests/plot/dev_probes_s10. Each was
wrong before (the comment on each case says how)."""

import pytest

from test_rules_s4 import orders_of

CAST = {"Matteo": "male", "Yusra": "female", "Cormac": "male", "Saoirse": "female", "Fiona": "female",
        "Gorm": "male"}


@pytest.mark.parametrize("plot, waiter, awaited", [
    ("Matteo pays at the counter and leaves. When he has gone, Yusra sits down at a table.", "Yusra", "Matteo"),
    ("Saoirse was at the wardrobe. Cormac sat on the bed; after he had sat down, she crossed over to the window.",
     "Saoirse", "Cormac"),
    ("Cormac walks to the window. Once he has got there, Saoirse sits on the sofa.", "Saoirse", "Cormac"),
])
def test_a_time_clause_restating_an_earlier_order_waits_for_it(nlp, scenes, plot, waiter, awaited):
    scene = "cafe" if "counter" in plot else "bedroom" if "bed" in plot else "living_room"
    orders = orders_of(plot, scenes[scene], CAST)
    last = len(orders.characters[awaited]) - 1
    first = next(o for o in orders.characters[waiter] if o.kind != "start")
    assert (awaited, last) in first.after  # was: no after (the clause added no order to wait for)
