# Crafter Stage. `make demo` builds the example shot; `make test` runs the whole suite.
# Both set up first; setup is idempotent and works on a fresh Debian machine.
VENV   := .venv
PYTHON := $(VENV)/bin/python
STAMP  := $(VENV)/.crafter-setup
# chromium + chromium-driver: the review page's browser test (tests/review/).
APT_PACKAGES := libllvm19 sweethome3d-furniture blender-data chromium chromium-driver
DEMO   := stages/demo/shot.usda
# Blender as a library for FBX/GLB export: bpy 5.0.1 needs numpy < 2, the pipeline numpy 2,
# so it lives in its own venv (pipeline/exchange/blender.py drives it by subprocess).
BLENDER_VENV   := .venv-blender
BLENDER_PYTHON := $(BLENDER_VENV)/bin/python
BLENDER_BPY    := bpy==5.0.1
# The Khronos glTF validator (npm), for GLB exports and their tests.
GLTF_VALIDATOR := gltf-validator@2.0.0-dev.3.10
# three.js (npm), the WebGL viewer of `crafter-stage review`, served from .node/.
THREE_JS       := three@0.170.0

.PHONY: setup demo test bench schemas clean

setup: $(STAMP)

$(STAMP): pyproject.toml Makefile
	@missing=$$(for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  if command -v apt-get >/dev/null 2>&1; then \
	    echo "installing Debian packages: $$missing"; \
	    SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	    $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	  else echo "warning: apt-get not available; missing Debian packages: $$missing"; fi; \
	fi
	test -x $(PYTHON) || python3 -m venv $(VENV)
	$(PYTHON) -m pip install -q --upgrade pip
	# torch first, pinned: this spec takes the CPU build; any other pulls a multi-GB CUDA build.
	$(PYTHON) -m pip install -q torch==2.13.0
	$(PYTHON) -m pip install -q -e '.[test]'
	test -x $(BLENDER_PYTHON) || python3 -m venv $(BLENDER_VENV)
	$(BLENDER_PYTHON) -m pip install -q $(BLENDER_BPY)
	if command -v npm >/dev/null 2>&1; then npm install -s --no-audit --no-fund --prefix .node $(GLTF_VALIDATOR) $(THREE_JS); \
	else echo "warning: npm not available; GLB exports will not be validated, review has no 3D view"; fi
	# Parse the body model's data once (minutes the first time; cached under ~/.cache).
	$(PYTHON) -m pipeline.body.warm_cache
	touch $(STAMP)

schemas: setup
	$(PYTHON) schemas/generate.py

demo: setup
	test -f $(DEMO) || $(VENV)/bin/crafter-stage new $(DEMO) --scene living_room \
	  --plot "Jack sits on the sofa. Amy walks in from the door and they hug." --cast "Jack:male,Amy:female"
	$(VENV)/bin/crafter-stage build $(DEMO)
	# The physical checks report; a broken threshold does not stop the preview.
	-$(VENV)/bin/crafter-stage check $(DEMO) --sheet renders/shot/motion_sheet.png
	# A short preview: the first 2 s, small and denoised (the whole shot: drop --frames/--res/--spp).
	$(VENV)/bin/crafter-stage render $(DEMO) --preset preview --frames 0-59 --res 320x180 --spp 8

# Two processes (pytest-xdist), each test file whole in one, so a file's fixtures are built once:
# CI's two cores both work (the suite took 30 min on one).
test: setup
	$(PYTHON) -m pytest tests -n 2 --dist loadfile

# Every bench runs, even after one misses a goal; make fails if any missed. The [bench] extra
# (FLIP) is for the benches only; bench/render_vs_cycles.py drives Blender in .venv-blender.
# Helper modules under bench/ are imported by the benches, not run.
BENCH_HELPERS := bench/image_error.py bench/cycles_job.py
bench: setup
	$(PYTHON) -m pip install -q -e '.[bench]'
	@missed=""; for script in $(filter-out $(BENCH_HELPERS),$(wildcard bench/*.py)); do echo "== $$script"; \
	  $(PYTHON) $$script || missed="$$missed $$script"; done; \
	if [ -n "$$missed" ]; then echo "goals missed in:$$missed"; exit 1; fi; echo "every bench met its goals"

clean:
	rm -rf stages/*/*.layers renders/*/
