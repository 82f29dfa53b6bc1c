"""Blender as a library, in its own Python: find it, run a :mod:`blender_job` request, report progress.

PyPI ``bpy`` 5.0.1 needs numpy < 2 and the pipeline needs numpy 2, so they cannot share
a venv: ``make setup`` installs bpy into ``.venv-blender`` beside ``.venv``, and the
exporters drive it through a subprocess. ``CRAFTER_BLENDER_PYTHON`` names another Python
that has bpy 5.0; a Python that imports bpy itself is used as it is.
"""
from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from pipeline.exchange.rig import ExportError

BLENDER_REQUIREMENT = "bpy==5.0.1"
BLENDER_VENV = Path(__file__).resolve().parents[2] / ".venv-blender"
JOB_SCRIPT = Path(__file__).with_name("blender_job.py")
_PREFIX = "crafter-job: "


def blender_python() -> str:
    """Return the path of a Python interpreter that imports ``bpy``, or raise ExportError."""
    configured = os.environ.get("CRAFTER_BLENDER_PYTHON")
    if configured:
        if not Path(configured).is_file():
            raise ExportError("names no file; point it at a Python that has bpy 5.0 "
                              f"(`pip install {BLENDER_REQUIREMENT}` in a Python 3.11 venv)",
                              f"CRAFTER_BLENDER_PYTHON={configured}")
        return configured
    venv_python = BLENDER_VENV / "bin" / "python"
    if venv_python.is_file():
        return str(venv_python)
    if importlib.util.find_spec("bpy") is not None:
        return sys.executable
    raise ExportError(f"FBX and GLB go through Blender, which is not installed: run `make setup` (it puts "
                      f"{BLENDER_REQUIREMENT} into {BLENDER_VENV.name}/), or set CRAFTER_BLENDER_PYTHON to a "
                      f"Python with {BLENDER_REQUIREMENT}", "export")


def run_job(request: dict, progress=None, script: Path = JOB_SCRIPT) -> dict:
    """Run one Blender job and return its result.

    Parameters
    ----------
    request : dict
        A :mod:`pipeline.exchange.blender_job` request (JSON-serialisable).
    progress : callable, optional
        Called as ``progress(step, done, total)`` for each step Blender reports.
    script : Path
        The job script Blender's Python runs as ``script REQUEST.json``; another one (e.g.
        ``bench/cycles_job.py``) speaks the same ``crafter-job:`` lines.

    Returns
    -------
    dict
        The job's ``result``.
    """
    python = blender_python()
    with tempfile.TemporaryDirectory(prefix="crafter-blender-") as folder:
        request_path = Path(folder) / "request.json"
        request_path.write_text(json.dumps(request))
        log_path = Path(folder) / "blender.log"
        with open(log_path, "w+") as log:
            process = subprocess.Popen([python, str(script), str(request_path)], stdout=subprocess.PIPE,
                                       stderr=log, text=True, cwd=folder)
            result = None
            for line in process.stdout:
                if not line.startswith(_PREFIX):
                    continue
                message = json.loads(line[len(_PREFIX):])
                if "result" in message:
                    result = message["result"]
                elif progress is not None:
                    progress(message["step"], message["done"], message["total"])
            code = process.wait()
            log.seek(0)
            tail = log.read()[-2000:]
    if code != 0 or result is None:
        raise RuntimeError(f"Blender job {request['job']!r} failed (exit {code}):\n{tail}")
    return result
