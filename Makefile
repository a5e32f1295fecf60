# Two entry points for a fresh Debian 12 machine: `make demo` and `make test`.
# Both install what is missing (scripts/install-deps is idempotent) and build with Ninja.
PRESET ?= release
BUILD := build/$(PRESET)
PY := .venv/bin/python
JOBS ?= $(shell nproc)

.PHONY: deps configure build demo test bench clean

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
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate animate examples/scenes/default.json --solver physics --preset vigorous \
		--out out/default_physics.glb
	@PYTHONPATH=$(BUILD)/python $(PY) -m brachiate animate examples/scenes/default.json --solver blend --preset vigorous \
		--weight 0.5 --out out/default_blend.glb

test: build
	@ctest --preset $(PRESET) -j $(JOBS)

bench: deps
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	@PYTHONPATH=build/bench/python $(PY) bench/run_benchmarks.py --build build/bench

clean:
	rm -rf build out
