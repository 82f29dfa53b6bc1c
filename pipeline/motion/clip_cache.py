"""Reuse of generated clips between builds of one shot (DESIGN §4: incremental inside a module).

A generator's clip is a pure function of what it is handed: the task (its order, target and
timing), the state it starts from, the random generator's state, and the scene, bodies, code
and frame rate every call shares. The cache keys each clip by the SHA-256 of all of them, so
editing one sentence regenerates the clips whose inputs changed (that order's and everything
after it that starts elsewhere or later) and reads the others back, byte for byte.

Clips live as pickles in ``<layers>/motion/.clips/<key>.pkl`` (written atomically); a build
keeps the ones it used and removes the rest. A file that cannot be read is regenerated.
"""
from __future__ import annotations

import dataclasses
import hashlib
import pickle
from pathlib import Path
from typing import Callable, TypeVar

import numpy as np

from pipeline.usdio.atomic import write_bytes

T = TypeVar("T")


def digest_value(value, digest) -> None:
    """Feed ``value`` to ``digest`` by value: dataclasses, tuples, lists, dicts, numpy arrays and
    scalars, each with its type (pickle's bytes depend on which equal objects are shared).

    Raises
    ------
    TypeError
        For a value of another kind (a clip input that cannot be keyed must not be guessed).
    """
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        digest.update(f"<{type(value).__qualname__}".encode())
        for field in dataclasses.fields(value):
            digest.update(field.name.encode() + b"=")
            digest_value(getattr(value, field.name), digest)
        digest.update(b">")
    elif isinstance(value, np.ndarray):
        digest.update(f"<nd {value.dtype.str} {value.shape}>".encode() + np.ascontiguousarray(value).tobytes())
    elif isinstance(value, (tuple, list)):
        digest.update(f"<{type(value).__name__} {len(value)}>".encode())
        for item in value:
            digest_value(item, digest)
    elif isinstance(value, dict):
        digest.update(f"<dict {len(value)}>".encode())
        for key in sorted(value, key=repr):
            digest_value(key, digest)
            digest_value(value[key], digest)
    elif value is None or isinstance(value, (bool, int, float, str, bytes, np.generic)):
        digest.update(f"<{type(value).__name__} {value!r}>".encode())
    else:
        raise TypeError(f"cannot key a clip input of type {type(value).__name__}")


class ClipCache:
    """Generated clips keyed by their inputs.

    Parameters
    ----------
    folder : Path or None
        Where the pickles live; None keeps nothing (every clip is generated).
    salt : str
        What every clip shares: the code, scene, cast and frame rate's digest.
    """

    def __init__(self, folder: Path | None, salt: str):
        self.folder = Path(folder) if folder is not None else None
        self.salt = salt.encode()
        self.used: set[str] = set()
        self.hits = self.misses = 0

    def key(self, inputs) -> str:
        """Return the hex SHA-256 of the salt and ``inputs`` (:func:`digest_value`)."""
        digest = hashlib.sha256(self.salt)
        digest_value(inputs, digest)
        return digest.hexdigest()

    def clip(self, inputs, make: Callable[[], T]) -> T:
        """Return the clip made from ``inputs``: read back if this cache has it, else ``make()``.

        The caller owns the returned object (it may append checks to it): the cache keeps
        its own copy as bytes.
        """
        if self.folder is None:
            return make()
        key = self.key(inputs)
        self.used.add(key)
        path = self.folder / f"{key}.pkl"
        if path.is_file():
            try:
                clip = pickle.loads(path.read_bytes())
                self.hits += 1
                return clip
            except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
                pass  # a damaged or outdated file: make it again
        clip = make()
        write_bytes(path, pickle.dumps(clip, protocol=5))
        self.misses += 1
        return clip

    def prune(self) -> None:
        """Remove the clips this build did not use."""
        if self.folder is None or not self.folder.is_dir():
            return
        for path in self.folder.glob("*.pkl"):
            if path.stem not in self.used:
                path.unlink(missing_ok=True)
