# Thin wrapper over CMakePresets.json. Everything real lives in CMake.
#   make render   install deps, build Release, render scenes/default.toml to out/
#   make test     install deps, build, run every test through ctest
#   make bench    build Release and run qjulia-bench
#   make fuzz     build the libFuzzer targets with clang and run each FUZZ_SECONDS (default 60)
PRESET ?= release
JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
BUILD  := build/$(PRESET)

.PHONY: all deps configure build render test bench info golden contact-sheet clean format fuzz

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

# The libFuzzer targets (clang), FUZZ_SECONDS each (default 60).
FUZZ_SECONDS ?= 60
fuzz: deps
	bash scripts/fuzz.sh $(FUZZ_SECONDS)

# Regenerate the golden-image references (only when a change to the images is intended).
golden: build
	mkdir -p out
	bash scripts/update-golden.sh $(BUILD)

contact-sheet: build
	bash scripts/contact-sheet.sh $(BUILD)

info: build
	$(BUILD)/qjulia info

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf build
