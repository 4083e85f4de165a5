# Thin wrapper over CMakePresets.json. Everything real lives in CMake.
#   make render   install deps, build Release, render scenes/default.toml to out/
#   make test     install deps, build, run every test through ctest
#   make bench    build Release and run qjulia-bench
PRESET ?= release
JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
BUILD  := build/$(PRESET)

.PHONY: all deps configure build render test bench info clean format

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake --preset $(PRESET)

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

# The default scene, as an EXR with every AOV and a PNG preview.
render: build
	mkdir -p out
	$(BUILD)/qjulia info
	$(BUILD)/qjulia render scenes/default.toml -o out/default.exr --preview out/default.png

test: build
	ctest --preset $(PRESET) -j $(JOBS)

bench: build
	$(BUILD)/qjulia-bench $(BENCH_ARGS)

info: build
	$(BUILD)/qjulia info

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf build
