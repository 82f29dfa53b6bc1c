"""Hand-written walk/sit/lie plots for the three presets: (kind, target object name or None)."""
PLOTS = {
    "living_room": [("walk", "Sofa"), ("sit", "Sofa"), ("stand", None), ("walk", None),
                    ("sit", "Armchair"), ("stand", None), ("walk", "TV_Stand")],
    "bedroom": [("walk", "Bed"), ("lie", "Bed"), ("stand", None), ("walk", "Desk"), ("sit", "Chair"),
                ("stand", None)],
    "cafe": [("walk", "Counter"), ("walk", "Sofa"), ("sit", "Sofa"), ("stand", None), ("walk", "Table_02"),
             ("sit", "Chair_03"), ("stand", None)],
}


def orders_for(grid, preset):
    from pipeline.plot.orders import Order

    return [(Order(kind, None if target is None else grid.object(target).label),
             None if target is None else grid.object(target)) for kind, target in PLOTS[preset]]
