"""Build anny's data caches for every topology we use: ``python -m pipeline.body.warm_cache``."""

import time

from pipeline.body.anny_source import TOPOLOGIES, cache_dir, load_anny


def main() -> None:
    """Build (or load) each cached anny model and print how long it took."""
    for topology in TOPOLOGIES:
        start = time.perf_counter()
        load_anny(topology)
        print(f"anny mixamo/{topology}: {time.perf_counter() - start:.1f} s ({cache_dir()})")


if __name__ == "__main__":
    main()
