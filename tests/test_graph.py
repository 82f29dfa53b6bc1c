"""The graph's contracts: it knows the module interface, not the modules."""
import subprocess
import sys

MODULE_PACKAGES = ("scene", "lighting", "plot", "cast", "motion", "augment", "camera", "render", "farm", "metrics", "modules")


def test_graph_imports_no_module():
    # A fresh interpreter: what importing the graph pulls in, nothing cached by other tests.
    loaded = subprocess.run(
        [sys.executable, "-c", "import sys, pipeline.graph; print(' '.join(sorted(sys.modules)))"],
        check=True, capture_output=True, text=True).stdout.split()
    packages = {name.split(".")[1] for name in loaded if name.startswith("pipeline.")}
    assert not packages & set(MODULE_PACKAGES), sorted(packages)
