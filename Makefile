# Two entry points for a fresh Debian 12 machine: `make demo` and `make test`.
# Both install what is missing (scripts/install-deps is idempotent) and build with Ninja.
PRESET ?= release
BUILD := build/$(PRESET)
PY := .venv/bin/python
JOBS ?= $(shell nproc)

.PHONY: deps configure build demo test sanitize fuzz bench baselines clean

# Rendering needs an X display; without one, a virtual X server (Debian's VTK is built for X only).
XRUN := $(if $(DISPLAY),,xvfb-run -a -s "-screen 0 1280x1024x24")

deps:
	@bash scripts/install-deps

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate plan examples/scenes/default.json --out out/default.json
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate animate examples/scenes/default.json \
		--out out/default.glb --out out/default.bvh --out out/default.csv
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate animate examples/scenes/default.json --solver physics \
		--out out/default_physics.glb
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate animate examples/scenes/default.json --solver blend \
		--weight 0.5 --out out/default_blend.glb
	@PYTHONPATH=$(BUILD)/python $(XRUN) $(PY) -m brachiate render examples/scenes/default.json \
		--out out/default.png --size 1280x720 --camera frame --time 0
	@PYTHONPATH=$(BUILD)/python $(XRUN) $(PY) -m brachiate render examples/scenes/default.json \
		--out out/default.mp4 --size 1280x720 --fps 30 --camera follow
	@if [ -n "$$DISPLAY" ]; then $(BUILD)/gui/editor/brachiate-editor examples/scenes/default.json; \
	else echo "no display: the editor is $(BUILD)/gui/editor/brachiate-editor; without a screen try" \
	  "xvfb-run -a $(BUILD)/gui/editor/brachiate-editor examples/scenes/default.json --screenshot out/editor.png"; fi

test: build
	@ctest --preset $(PRESET) -j $(JOBS)
	@$(MAKE) --no-print-directory sanitize

# The core and its Catch2 tests under AddressSanitizer and UndefinedBehaviorSanitizer
# (float-cast-overflow included), halting on the first error.
sanitize: deps
	@cmake --preset sanitize >/dev/null
	@cmake --build --preset sanitize -j $(JOBS)
	@ctest --preset sanitize -j $(JOBS)

# The mutation fuzzer at length (make test runs 3000 cases); failing inputs go to build/fuzz-findings.
FUZZ_CASES ?= 100000
FUZZ_SEED ?= 1
fuzz: build
	@PYTHONPATH=$(BUILD)/python $(PY) tests/fuzz/fuzz.py --cases $(FUZZ_CASES) --seed $(FUZZ_SEED) \
		--workers $(JOBS) --keep build/fuzz-findings

bench: deps
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	@PYTHONPATH=build/bench/python $(PY) bench/run_benchmarks.py --build build/bench

# Rewrites the golden images in tests/baselines/ from the current build; check them, then commit.
baselines: build
	@BRACHIATE_RESET_BASELINES=1 ctest --preset $(PRESET) -L view --output-on-failure

clean:
	rm -rf build out
