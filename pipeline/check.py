"""``crafter-stage check``: USD's validators plus each module's own checks."""
from __future__ import annotations

from dataclasses import dataclass, field

from pxr import Usd, UsdValidation

from pipeline.shot import Shot


@dataclass
class CheckResult:
    """Problems found in a shot: ``errors`` fail the check, ``warnings`` do not."""

    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    facts: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.errors

    def to_json(self) -> dict:
        return {"ok": self.ok, "errors": self.errors, "warnings": self.warnings, **self.facts}


def usd_validation(stage: Usd.Stage) -> tuple[list[str], list[str]]:
    """Return (errors, warnings) from every registered ``UsdValidation`` validator."""
    validators = UsdValidation.ValidationRegistry().GetOrLoadAllValidators()
    errors, warnings = [], []
    for problem in UsdValidation.ValidationContext(validators).Validate(stage):
        if problem.HasNoError():
            continue
        text = f"{problem.GetName()}: {problem.GetMessage()}"
        kind = problem.GetType()
        if kind == UsdValidation.ValidationErrorType.Error:
            errors.append(text)
        elif kind == UsdValidation.ValidationErrorType.Warn:
            warnings.append(text)
    return errors, warnings


def check_shot(shot: Shot) -> CheckResult:
    """Validate the shot's composed stage and run the module checks."""
    from pipeline.scene.load import check_scene

    stage = Usd.Stage.Open(str(shot.path))
    result = CheckResult()
    result.errors, result.warnings = usd_validation(stage)
    if stage.GetPrimAtPath("/Shot/Scene"):
        scene_errors, facts = check_scene(stage)
        result.errors += scene_errors
        result.facts["scene"] = facts
    else:
        result.warnings.append("no /Shot/Scene yet: run `crafter-stage build`")
    return result
