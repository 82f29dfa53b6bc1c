"""Regenerate the codeless Crafter schemas from ``crafter/schema.usda``.

Run ``python schemas/generate.py`` after editing ``schema.usda``; a test fails when the
committed ``generatedSchema.usda`` / ``plugInfo.json`` are stale. ``--check`` compares only.
"""
import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent / "crafter"
GENERATED = ("generatedSchema.usda", "plugInfo.json")
PLACEHOLDERS = {
    "@PLUG_INFO_LIBRARY_PATH@": "",
    "@PLUG_INFO_RESOURCE_PATH@": ".",
    "@PLUG_INFO_ROOT@": ".",
}


def generate(out_dir: Path) -> None:
    """Write the generated files for ``crafter/schema.usda`` into ``out_dir``."""
    subprocess.run(
        [sys.executable, "-m", "pxr.Usd.usdGenSchema", str(HERE / "schema.usda"), str(out_dir)],
        check=True, capture_output=True, text=True,
    )
    plug_info = out_dir / "plugInfo.json"
    text = plug_info.read_text()
    for placeholder, value in PLACEHOLDERS.items():
        text = text.replace(placeholder, value)
    plug_info.write_text(text)


def stale_files() -> list[str]:
    """Return the names of committed generated files that differ from a fresh generation."""
    with tempfile.TemporaryDirectory() as tmp:
        generate(Path(tmp))
        return [name for name in GENERATED
                if not (HERE / name).exists()
                or (Path(tmp) / name).read_text() != (HERE / name).read_text()]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--check", action="store_true", help="only report stale files")
    if parser.parse_args().check:
        stale = stale_files()
        print("stale: " + ", ".join(stale) if stale else "up to date")
        return 1 if stale else 0
    generate(HERE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
