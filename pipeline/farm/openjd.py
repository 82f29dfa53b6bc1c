"""Export a job as an Open Job Description template (jobtemplate-2023-09, TASK_CHUNKING).

Per shot three steps that call ``crafter-stage``: ``<shot>-build``; ``<shot>-render`` over a
``CHUNK[INT]`` frame parameter (contiguous chunks of the job's size) that depends on the
build; ``<shot>-encode`` that depends on the render step and writes the MP4 and contact
sheet (every frame is done by then, so it only reads them). The ``CrafterStage`` job
parameter names the executable, so a studio points it at its own install. Run it on AWS
Deadline Cloud, or locally with ``openjd run job.yaml --step <shot>-render --task-param Frame=0-7``.
"""
from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

from pipeline.farm.job import FarmError, Job

EXTENSIONS = ["TASK_CHUNKING"]


def _crafter_stage() -> str:
    beside = Path(sys.executable).parent / "crafter-stage"
    return str(beside) if beside.is_file() else (shutil.which("crafter-stage") or "crafter-stage")


def _step_name(key: str, kind: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]", "_", f"{key}-{kind}")[:64]


def _frames_of(job: Job, shot) -> tuple[int, int]:
    if shot.frames is not None:
        return shot.frames
    from pipeline.usdio.open import open_stage

    stage = open_stage(Path(shot.path))
    return int(stage.GetStartTimeCode()), int(stage.GetEndTimeCode())


def _action(*args: str) -> dict:
    return {"actions": {"onRun": {"command": "{{Param.CrafterStage}}", "args": list(args)}}}


def job_template(job: Job) -> dict:
    """Return the job's Open Job Description template as a dict (YAML/JSON-ready)."""
    settings = job.settings
    quality = ["--res", f"{settings['res'][0]}x{settings['res'][1]}", "--spp", str(settings["spp"]),
               "--denoise" if settings["denoise"] else "--no-denoise"]
    if settings["camera"]:
        quality += ["--camera", settings["camera"]]
    steps = []
    for shot in job.shots:
        first, last = _frames_of(job, shot)
        out = ["--out", shot.render_dir]
        build, render, encode = (_step_name(shot.key, kind) for kind in ("build", "render", "encode"))
        steps.append({"name": build, "script": _action("build", shot.path)})
        steps.append({
            "name": render, "dependencies": [{"dependsOn": build}],
            "parameterSpace": {"taskParameterDefinitions": [{
                "name": "Frame", "type": "CHUNK[INT]", "range": f"{first}-{last}",
                "chunks": {"defaultTaskCount": job.chunk, "rangeConstraint": "CONTIGUOUS"}}]},
            "script": _action("render", shot.path, "--frames", "{{Task.Param.Frame}}", "--no-movie",
                              *quality, *out)})
        steps.append({"name": encode, "dependencies": [{"dependsOn": render}],
                      "script": _action("render", shot.path, "--frames", f"{first}-{last}",
                                        *quality, *out)})
    return {"specificationVersion": "jobtemplate-2023-09", "extensions": EXTENSIONS,
            "name": f"crafter-stage {job.id}",
            "parameterDefinitions": [{"name": "CrafterStage", "type": "STRING",
                                      "default": _crafter_stage(),
                                      "description": "the crafter-stage executable on the workers"}],
            "steps": steps}


def validate_template(template: dict) -> None:
    """Raise FarmError unless ``template`` is a valid Open Job Description job template."""
    try:
        from openjd.model import DecodeValidationError, decode_job_template
    except ImportError:
        raise FarmError("validating needs the openjd-model package: pip install openjd-model",
                        "farm export") from None
    try:
        decode_job_template(template=template, supported_extensions=EXTENSIONS)
    except DecodeValidationError as error:
        raise FarmError(f"the exported template is not valid Open Job Description: {error}",
                        "farm export") from None


def export_openjd(job: Job, path: Path) -> Path:
    """Write the job's validated template to ``path`` (YAML) atomically and return ``path``."""
    import yaml

    from pipeline.usdio.atomic import write_text

    template = job_template(job)
    validate_template(template)
    return write_text(Path(path), yaml.safe_dump(template, sort_keys=False))
