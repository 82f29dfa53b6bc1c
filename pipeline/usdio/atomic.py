"""Atomic writes: a temp file in the target's folder, then ``os.replace``.

A reader (or a rerun after ``kill -9``) sees either the old file or the complete new one,
never a partial file. Temp names keep the extension so USD picks the right file format.
"""
import hashlib
import io
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from pxr import Sdf, UsdUtils


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


_FILE_MODE = 0o666 & ~_umask()


TEMP_MARK = ".crafter-tmp-"


def _temp_path(target: Path) -> Path:
    handle, name = tempfile.mkstemp(prefix=f".{target.stem}{TEMP_MARK}", suffix=target.suffix or ".tmp",
                                    dir=target.parent)
    os.close(handle)
    # mkstemp makes 0600 files; give the final file the mode a plain open() would.
    os.chmod(name, _FILE_MODE)
    return Path(name)


def write_bytes(target: Path, data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically and return ``target``."""
    target.parent.mkdir(parents=True, exist_ok=True)
    temp = _temp_path(target)
    try:
        with open(temp, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temp, target)
    finally:
        temp.unlink(missing_ok=True)
    return target


@contextmanager
def replacing(target: Path):
    """Yield a temp path beside ``target`` for a writer that takes a file name (an exporter,
    a packager); when the block ends without an exception, the temp file replaces ``target``.

    The temp name keeps ``target``'s extension, so writers that pick a format from it work.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    temp = _temp_path(target)
    try:
        yield temp
        with open(temp, "rb") as handle:
            os.fsync(handle.fileno())
        os.replace(temp, target)
    finally:
        temp.unlink(missing_ok=True)


def write_text(target: Path, text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically and return ``target``."""
    return write_bytes(target, text.encode("utf-8"))


def save_layer(layer: Sdf.Layer, target: Path) -> Path:
    """Export ``layer`` to ``target`` atomically (format from the extension) and return it.

    A ``.usdc`` target is written from the layer's own text parsed afresh: USD's binary
    writer lays out its tables by how the layer was built in memory, so the same content
    built twice gave files differing in a few bytes about one run in two; a layer parsed
    from text writes the same bytes every time (the round trip is exact).
    A layer already open at ``target`` in this process is reloaded so later opens see the
    new content rather than USD's cached copy.
    """
    target.parent.mkdir(parents=True, exist_ok=True)
    if target.suffix == ".usdc":
        canonical = Sdf.Layer.CreateAnonymous(".usdc")
        canonical.ImportFromString(layer.ExportToString())
        layer = canonical
    temp = _temp_path(target)
    try:
        if not layer.Export(str(temp)):
            raise OSError(f"USD could not write {temp}")
        with open(temp, "rb") as handle:
            os.fsync(handle.fileno())
        os.replace(temp, target)
    finally:
        temp.unlink(missing_ok=True)
    cached = Sdf.Layer.Find(str(target))
    if cached is not None:
        cached.Reload(force=True)
    return target


def file_sha256(path: Path) -> str:
    """Return the hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def dependencies_sha256(path: Path) -> str:
    """Return the hex SHA-256 over a layer and every layer and asset it depends on, recursively.

    Covers its sublayers, referenced and payloaded layers and asset files (textures, HDRIs, ...),
    as ``UsdUtils.ComputeAllDependencies`` lists them; paths enter relative to the layer's
    folder, so a moved shot folder keeps its hash.
    """
    path = Path(path).resolve()
    layers, assets, _ = UsdUtils.ComputeAllDependencies(str(path))
    files = {Path(layer.realPath) for layer in layers if layer.realPath}
    files |= {Path(asset) for asset in assets if asset}
    digest = hashlib.sha256()
    for file in sorted(files):
        if file.is_file():
            digest.update(f"{os.path.relpath(file, path.parent)}\0{file_sha256(file)}\n".encode())
    return digest.hexdigest()


def save_npy(array: np.ndarray, target: Path) -> Path:
    """Write ``array`` as a ``.npy`` file atomically (byte-deterministic) and return ``target``."""
    buffer = io.BytesIO()
    np.save(buffer, np.ascontiguousarray(array), allow_pickle=False)
    return write_bytes(target, buffer.getvalue())


def remove_stale_temps(folder: Path, stem: str = "*", recursive: bool = True) -> list[Path]:
    """Delete temp files an interrupted writer (``kill -9``) left in ``folder``; return them.

    ``stem`` limits it to the temps of one target name. Only call this where no other
    process is writing those files (the build owns its layers folder and its shot).
    """
    pattern = f".{stem}{TEMP_MARK}*"
    found = Path(folder).rglob(pattern) if recursive else Path(folder).glob(pattern)
    stale = [path for path in found if path.is_file()]
    for path in stale:
        path.unlink(missing_ok=True)
    return stale
