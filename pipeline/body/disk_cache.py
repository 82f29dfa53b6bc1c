"""Built bodies kept on disk, so a new process skips loading anny (~3.5 s) for a known body.

One ``<key>.npz`` per body under ``$XDG_CACHE_HOME/crafter-stage/bodies/``: the arrays of a
``BodyModel`` plus its other fields as JSON. The key hashes the build arguments, the source of
the modules that build a body and anny's version, so changed code or a new anny never reads an
old entry. Entries are written atomically; an unreadable one is rebuilt.
"""
from __future__ import annotations

import dataclasses
import hashlib
import io
import json
from importlib.metadata import version
from pathlib import Path

import numpy as np

from pipeline.body.anny_source import cache_dir
from pipeline.usdio.atomic import write_bytes

#: Modules whose code decides what a built body holds.
BUILDER_SOURCES = ("model.py", "markers.py", "regions.py", "anny_source.py")


def cache_folder() -> Path:
    """Return the folder of cached bodies, beside anny's own cache."""
    return cache_dir().parent / "bodies"


def body_key(gender: float, seed: int, params_json: str) -> str:
    """Return the cache key (hex) of one body build."""
    digest = hashlib.sha256(f"{gender!r}|{seed}|{params_json}|anny {version('anny')}".encode())
    here = Path(__file__).parent
    for name in BUILDER_SOURCES:
        digest.update((here / name).read_bytes())
    return digest.hexdigest()[:40]


def load_body(key: str, body_type: type):
    """Return the cached ``body_type`` (``BodyModel``) for ``key``, or ``None`` if absent or unreadable."""
    path = cache_folder() / f"{key}.npz"
    try:
        with np.load(path, allow_pickle=False) as stored:
            fields = json.loads(str(stored["__fields__"]))
            arrays = {name: stored[name] for name in stored.files if name != "__fields__"}
    except (OSError, ValueError, KeyError):
        return None
    for array in arrays.values():
        array.flags.writeable = False
    fields = {name: tuple(value) if isinstance(value, list) else value for name, value in fields.items()}
    try:
        return body_type(**fields, **arrays)
    except TypeError:
        return None


def save_body(key: str, body) -> Path:
    """Write ``body`` (a ``BodyModel``) under ``key`` atomically and return the path."""
    arrays, fields = {}, {}
    for field in dataclasses.fields(body):
        value = getattr(body, field.name)
        (arrays if isinstance(value, np.ndarray) else fields)[field.name] = value
    buffer = io.BytesIO()
    np.savez(buffer, __fields__=np.array(json.dumps(fields)), **arrays)
    return write_bytes(cache_folder() / f"{key}.npz", buffer.getvalue())
