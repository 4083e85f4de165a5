# Thin wrapper over CMakePresets.json. Everything real lives in CMake.
#   make render    install what a render needs, build Release, render scenes/default.toml to out/
#   make test      install the test extras too, build, run every test through ctest
#   make bench     build Release and run qjulia-bench (BENCH_ARGS=... for its flags)
#   make bench-report  the kernel cases as a picture, out/bench-report.png
#   make package   build the .deb (CPack) into build/<preset>/
#   make fuzz      build the libFuzzer targets with clang and run each FUZZ_SECONDS (default 60)
PRESET ?= release
JOBS   ?= $(shell nproc 2>/dev/null || echo 2)
BUILD  := build/$(PRESET)

.PHONY: all deps deps-test configure configure-render build build-render render test bench \
        bench-report \
        package info golden contact-sheet clean format fuzz

all: build

deps:
	bash scripts/install-deps.sh

deps-test:
	bash scripts/install-deps.sh --test

# A render needs neither GoogleTest nor Google Benchmark: tests and benchmarks stay off.
configure-render: deps
	cmake --preset $(PRESET) -DBUILD_TESTING=OFF -DQJULIA_BENCH=OFF

configure: deps-test
	cmake --preset $(PRESET) -DBUILD_TESTING=ON -DQJULIA_BENCH=ON

build-render: configure-render
	cmake --build --preset $(PRESET) -j $(JOBS)

build: configure
	cmake --build --preset $(PRESET) -j $(JOBS)

# The default scene, as an EXR with every AOV and a PNG preview.
render: build-render
	mkdir -p out
	$(BUILD)/qjulia info
	$(BUILD)/qjulia render scenes/default.toml -o out/default.exr --preview out/default.png

test: build
	ctest --preset $(PRESET) -j $(JOBS)

bench: build
	$(BUILD)/qjulia-bench $(BENCH_ARGS)

# The kernel cases (one thread, BENCH_ARGS for more flags) drawn as out/bench-report.png, with
# Debian's python3 (where python3-matplotlib installs).
bench-report: build
	bash scripts/install-deps.sh --bench
	mkdir -p out
	$(BUILD)/qjulia-bench --benchmark_filter='^(julia|baseline)/.*threads:1$$' \
	    --benchmark_format=json \
	    $(BENCH_ARGS) > out/bench-report.json
	/usr/bin/python3 scripts/bench-report.py out/bench-report.json out/bench-report.png

package: build
	cd $(BUILD) && cpack

# The libFuzzer targets (clang), FUZZ_SECONDS each (default 60).
FUZZ_SECONDS ?= 60
fuzz: deps-test
	bash scripts/fuzz.sh $(FUZZ_SECONDS)

# Regenerate the golden-image references (only when a change to the images is intended).
golden: build
	mkdir -p out
	bash scripts/update-golden.sh $(BUILD)

contact-sheet: build
	bash scripts/contact-sheet.sh $(BUILD)

info: build-render
	$(BUILD)/qjulia info

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf build
