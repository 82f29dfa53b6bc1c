"""Error classes: each names the file, prim or order at fault and how to fix it.

The CLI prints ``str(error)`` on one line and exits 2 for any ``CrafterError``.
"""


class CrafterError(Exception):
    """A user error: bad input that the user can fix.

    Parameters
    ----------
    message : str
        What is wrong and how to fix it.
    where : str, optional
        The file, prim path or order the problem is in.
    """

    def __init__(self, message: str, where: str | None = None):
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


class ShotError(CrafterError):
    """The shot root layer is missing, unreadable or malformed."""


class SceneError(CrafterError):
    """The scene preset or asset cannot be turned into a scene layer."""


class OrderError(CrafterError):
    """A plot or order list cannot be turned into valid orders."""


class CastError(CrafterError):
    """A character's description cannot be turned into a body."""


class MotionError(CrafterError):
    """An order cannot be animated (unreachable target, no free approach, ...)."""


class RenderError(CrafterError):
    """A stage cannot be rendered as asked."""


class LimitError(CrafterError):
    """An input is larger than a stated limit (``pipeline.limits``)."""


class ReviewError(CrafterError):
    """A review request names a layer the shot does not have, or the shot cannot be reviewed."""
