"""Route points: where a walk order goes, sampled on the walkable grid (upstream rule)."""
import numpy as np

from pipeline.errors import SceneError
from pipeline.scene.navmesh import WalkableGrid

FAILS_PER_GROWTH = 20


def sample_route_point(grid: WalkableGrid, rng: np.random.Generator, target_bounds: np.ndarray | None,
                       room_bounds: np.ndarray, max_tries: int = 2000, target_name: str | None = None
                       ) -> np.ndarray:
    """Return a random walkable point, anywhere in the room or near a target object.

    Without a target, points are drawn uniformly in the room's xy box until one is
    walkable. With a target, they are drawn uniformly in the target's xy box scaled
    about its centre by ``2 + fails // 20`` (the box grows by 1x every 20 failures),
    as upstream Sitcom-Crafter does. Two xy draws per try, so the result depends only
    on the generator's state.

    Parameters
    ----------
    grid : WalkableGrid
    rng : numpy.random.Generator
    target_bounds : (2, 3) float or None
        The target object's box, metres; None for a free walk.
    room_bounds : (2, 3) float
        The room's box, metres.
    max_tries : int
        Draws before giving up.
    target_name : str, optional
        Names the target in the error.

    Returns
    -------
    xy : (2,) float64
        Metres.

    Raises
    ------
    SceneError
        After ``max_tries`` draws without a walkable point.
    """
    room_bounds = np.asarray(room_bounds, dtype=np.float64)
    if target_bounds is not None:
        target_bounds = np.asarray(target_bounds, dtype=np.float64)
        centre = target_bounds[:, :2].mean(axis=0)
        half = 0.5 * (target_bounds[1, :2] - target_bounds[0, :2])
    for fails in range(max_tries):
        if target_bounds is None:
            low, high = room_bounds[0, :2], room_bounds[1, :2]
        else:
            scale = 2 + fails // FAILS_PER_GROWTH
            low, high = centre - scale * half, centre + scale * half
        xy = rng.uniform(low, high)
        if grid.is_walkable(xy[None])[0]:
            return xy
    what = "anywhere in the room" if target_bounds is None else f"near {target_name or 'the target'} " \
        f"(box {np.round(target_bounds, 2).tolist()})"
    raise SceneError(f"no walkable route point found {what} after {max_tries} tries; free some floor "
                     f"around it or lower the agent radius", where=target_name)
