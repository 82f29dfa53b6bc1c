"""Mitsuba variant selection: ``llvm_ad_rgb`` when LLVM is available, else ``scalar_rgb``."""
from __future__ import annotations

import os
import warnings
from pathlib import Path

DEBIAN_LIBLLVM = Path("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1")
PREFERRED_VARIANT = "llvm_ad_rgb"
FALLBACK_VARIANT = "scalar_rgb"


def mitsuba():
    """Return the ``mitsuba`` module with a variant set (``llvm_ad_rgb``, else ``scalar_rgb``).

    Debian's default LLVM 15 crashes Mitsuba's LLVM backend, so ``DRJIT_LIBLLVM_PATH`` is
    pointed at Debian's ``libllvm19`` when it is installed and the variable is unset. When the
    LLVM variant cannot start, the scalar variant is used with a warning (about 2x slower).
    """
    if DEBIAN_LIBLLVM.is_file():
        os.environ.setdefault("DRJIT_LIBLLVM_PATH", str(DEBIAN_LIBLLVM))
    import mitsuba as mi

    if mi.variant() is not None:
        return mi
    try:
        mi.set_variant(PREFERRED_VARIANT)
    except (ImportError, RuntimeError, AttributeError) as error:
        warnings.warn(f"Mitsuba variant {PREFERRED_VARIANT} unavailable ({error}); rendering with "
                      f"{FALLBACK_VARIANT}, which is slower. Install Debian's libllvm19 to fix.",
                      RuntimeWarning, stacklevel=2)
        mi.set_variant(FALLBACK_VARIANT)
    return mi


def set_render_threads(threads: int | None) -> None:
    """Give Mitsuba's (Dr.Jit's) thread pool ``threads`` threads; ``None`` keeps all cores.

    A farm machine running several workers gives each its share of the cores, so the
    workers' renders do not compete for the same ones.
    """
    if threads is None:
        return
    if threads < 1:
        from pipeline.errors import RenderError

        raise RenderError(f"render threads must be >= 1, not {threads}", where="--threads")
    mitsuba()
    import drjit

    drjit.set_thread_count(int(threads))
