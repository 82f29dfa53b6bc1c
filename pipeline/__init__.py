"""Crafter Stage: plot + scene -> a USD stage, one layer per pipeline step.

Importing the package registers the codeless ``Crafter*`` schemas with USD, the same
plugin usdview users load with ``PXR_PLUGINPATH_NAME=<repo>/schemas``.
"""
from pathlib import Path

from pxr import Plug

SCHEMA_DIR = Path(__file__).resolve().parent.parent / "schemas" / "crafter"

Plug.Registry().RegisterPlugins(str(SCHEMA_DIR))
