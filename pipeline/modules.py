"""The pipeline's modules, in dependency order: the one list that the CLI, the farm and the
benchmarks hand to ``pipeline.graph`` (which knows the module interface, not the modules)."""
from __future__ import annotations

from pipeline.augment.module import COLLISION, FEET, HANDS, SYNC
from pipeline.camera.module import camera_module
from pipeline.cast.module import CAST
from pipeline.graph import Module
from pipeline.lighting.module import LIGHTING
from pipeline.motion.module import MOTION
from pipeline.plot.module import ORDERS
from pipeline.scene.module import SCENE


def registry() -> dict[str, Module]:
    """Return every module by name, in dependency order."""
    modules = [SCENE, LIGHTING, ORDERS, CAST, MOTION, SYNC, COLLISION, FEET, HANDS]
    modules.append(camera_module(modules))
    return {module.name: module for module in modules}
