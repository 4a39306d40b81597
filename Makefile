# Entry points. Every target installs what is missing first (scripts/install-deps.sh).
#   make demo   build and run the main job on the embedded default data -> out/demo/
#   make test   build and run the whole test suite (ctest)
#   make fuzz   build the libFuzzer targets with clang and run each for a bounded time
#   make asan   build and run the libgeom suite under AddressSanitizer + UBSan
#   make asan-all  the same for every suite (PCL translation units included)
#   make bench  build and run the benchmarks (apps/bench)
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps build demo test fuzz asan asan-all bench format clean

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build build -j $(JOBS)

demo: build
	@bash scripts/demo.sh build/bin/tactile out/demo

test: build
	cd build && ctest --output-on-failure -j $(JOBS) -LE fuzz

fuzz: deps
	CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DTACTILE_FUZZ=ON -DTACTILE_BUILD_TESTS=OFF -DTACTILE_BUILD_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzzers
	cd build-fuzz && ctest --output-on-failure -L fuzz

asan: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS) --target geom_tests
	ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/cmake/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1 build-asan/bin/geom_tests

asan-all: deps
	cmake --preset asan
	cmake --build --preset asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -LE fuzz

bench: build
	build/bin/tactile_bench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build build-fuzz build-asan out
