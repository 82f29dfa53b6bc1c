"""The anny body model (PyPI ``anny``), loaded offline from the user's cache.

Only the ``mixamo`` rig and the ``anny`` / ``notoes_collapse3pc`` topologies are
used. The SMPL/SMPL-X topologies download non-commercial data and are refused.
torch and anny are imported lazily, on first use.
"""

import functools
import os
from pathlib import Path

from pipeline.errors import CastError

RIG = "mixamo"
BODY_TOPOLOGY = "anny"
PROXY_TOPOLOGY = "notoes_collapse3pc"
TOPOLOGIES = (BODY_TOPOLOGY, PROXY_TOPOLOGY)


def cache_dir() -> Path:
    """Return the anny cache folder: ``$XDG_CACHE_HOME/crafter-stage/anny`` (default ``~/.cache``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "crafter-stage" / "anny"


@functools.lru_cache(maxsize=None)
def load_anny(topology: str):
    """Return the ``anny.Anny`` model of the mixamo rig on ``topology`` (float64, CPU).

    The first call per topology builds anny's data cache (~80 s, ~0.8 GB of
    memory); later calls load it in under a second.

    Parameters
    ----------
    topology : str
        ``"anny"`` (13,718 vertices) or ``"notoes_collapse3pc"`` (369 vertices).
    """
    if topology not in TOPOLOGIES:
        raise CastError(f"topology {topology!r} is not allowed; use one of {TOPOLOGIES}", where="anny")
    os.environ.setdefault("ANNY_CACHE_DIR", str(cache_dir()))
    try:
        import anny
        import anny.paths
    except ImportError as error:
        raise CastError("the body model needs the 'anny' package: pip install anny==0.6.2", where="anny") from error
    anny.paths.set_anny_cache_path(os.environ["ANNY_CACHE_DIR"])
    return anny.Anny(rig=RIG, topology=topology, pose_parameterization="local-ref", skinning_method="lbs")
