"""The Khronos glTF validator (npm ``gltf-validator``) run on a GLB through Node.js.

``make setup`` installs the validator into ``.node/`` when ``npm`` is there;
``CRAFTER_GLTF_VALIDATOR`` names another copy of the package folder. The report is the
validator's own (``issues.numErrors``, ``issues.messages``, ...).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

GLTF_VALIDATOR = "gltf-validator@2.0.0-dev.3.10"
VALIDATOR_DIR = Path(__file__).resolve().parents[2] / ".node" / "node_modules" / "gltf-validator"

_SCRIPT = """
const validator = require(process.argv[1]);
const bytes = new Uint8Array(require("fs").readFileSync(process.argv[2]));
validator.validateBytes(bytes, {maxIssues: 200, format: "glb"})
  .then((report) => process.stdout.write(JSON.stringify(report)))
  .catch((error) => { process.stderr.write(String(error)); process.exit(1); });
"""


def validator_command() -> list[str] | None:
    """Return the ``node -e`` command that validates a GLB, or None when Node or the validator is missing."""
    node = shutil.which("node")
    package = Path(os.environ.get("CRAFTER_GLTF_VALIDATOR", VALIDATOR_DIR))
    if node is None or not (package / "package.json").is_file():
        return None
    return [node, "-e", _SCRIPT, str(package)]


def validate_glb(path: Path) -> dict:
    """Return the validator's report on a GLB, or ``{"skipped": why}`` when it is not installed.

    Returns
    -------
    dict
        ``errors`` and ``warnings``: ``"CODE: message (JSON pointer)"`` lines (severity 0
        and 1); ``validator``: its name and version.
    """
    command = validator_command()
    if command is None:
        return {"skipped": f"Node.js or {GLTF_VALIDATOR} is not installed (`make setup` installs it into .node/)"}
    completed = subprocess.run(command + [str(path)], capture_output=True, text=True, timeout=300)
    if completed.returncode != 0:
        raise RuntimeError(f"the glTF validator failed on {path}: {completed.stderr.strip()[-1000:]}")
    report = json.loads(completed.stdout)
    found = {0: [], 1: []}
    for message in report["issues"]["messages"]:
        if message["severity"] in found:
            found[message["severity"]].append(f"{message['code']}: {message['message']} ({message.get('pointer', '')})")
    return {"errors": found[0], "warnings": found[1], "validator": f"gltf-validator {report.get('validatorVersion')}"}
