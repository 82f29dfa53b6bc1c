"""Deterministic random generators (DESIGN §7): one per (shot seed, module, keys)."""
import hashlib

import numpy as np


def seeded_rng(seed: int, *keys: str | int) -> np.random.Generator:
    """Return a generator seeded from the shot seed and any keys (module, character, index)."""
    words = [seed & 0xFFFFFFFF]
    words += [int.from_bytes(hashlib.sha256(str(key).encode()).digest()[:4], "little") for key in keys]
    return np.random.default_rng(np.random.SeedSequence(words))
