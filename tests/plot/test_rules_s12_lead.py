"""Parser rules the lead added in session 12 (issue 13), each failing on main cbbdeef before it."""
import pytest

from pipeline.errors import OrderError

from test_rules_s4 import orders_of

CAST = {"Tom": "male", "Amy": "female", "Jack": "male", "Signe": "female"}


def rows(orders, name):
    return [(o.kind, o.action or o.target, o.partner) for o in orders.characters[name]]


@pytest.mark.parametrize("plot", ["Tom walks over. Amy hugs him.", "Amy is on the sofa. Tom walks over. She kisses him.",
                                  "Amy walks over. Tom kisses her cheek."])
def test_a_walk_over_goes_to_the_one_who_then_does_it_to_the_walker(nlp, scenes, plot):
    orders = orders_of(plot, scenes["living_room"], CAST)
    walker, other = ("Amy", "Tom") if plot.startswith("Amy walks") else ("Tom", "Amy")
    walk = [r for r in rows(orders, walker) if r[0] == "walk"]
    assert walk and walk[0][2] == other  # was: an unknown act 'walks over', no walk
    assert not any(r[0] == "act" for r in rows(orders, walker))


def test_a_walk_over_before_someone_else_s_interaction_stays_unknown(nlp, scenes):
    # a guard: 'Amy hugs Jack' is not done to Tom, so nothing says where he walks
    orders = orders_of("Tom walks over. Amy hugs Jack.", scenes["living_room"], CAST)
    assert not any(r[0] == "walk" for r in rows(orders, "Tom"))


def test_a_missing_thing_after_the_seat_is_no_error(nlp, scenes):
    # 'buries' read as a noun hangs 'in a cushion' on 'lies': the sofa is the seat, the cushion no error
    orders = orders_of("Signe lies on the sofa and buries her face in a cushion.", scenes["living_room"], CAST)
    assert rows(orders, "Signe")[0][:2] == ("start", "sofa")
    with pytest.raises(OrderError, match="grand piano"):  # a seat the scene lacks is still the writer's error
        orders_of("Signe sits on the grand piano.", scenes["living_room"], CAST)
