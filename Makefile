# Thin wrapper: set-up, build, run, test. All real logic lives in CMake and scripts/.
#   make run              install missing packages, build Release into build/, start clearway
#   make test             same set-up, then the whole suite with ctest
#   make test SANITIZE=1  address + undefined sanitizers, asserts on, into build-asan/ (builds and runs the
#                         unit tests only)
#   make bench            all benchmarks (not part of make test); BENCH=ecs runs cw_bench_ecs only
#   make soak             a 30-minute headless drive checked for NaN, collisions and memory (SOAK_MINUTES)
#   make fuzz             every libFuzzer target (clang, build-fuzz/) for FUZZ_SECONDS each (default 60)
JOBS ?= 2
# The builds are CMakePresets.json's: release into build/, asan into build-asan/.
ifeq ($(SANITIZE),1)
  PRESET = asan
  BUILD_DIR = build-asan
else
  PRESET = release
  BUILD_DIR = build
endif

.PHONY: all setup configure build run test bench soak fuzz clean
all: build

setup:
	@bash scripts/setup-deps.sh

configure: setup
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j$(JOBS)

run: build
	@bash scripts/run.sh $(BUILD_DIR)/game/clearway $(ARGS)

test: build
	@ctest --preset $(PRESET) -j$(JOBS) $(CTEST_ARGS)

# Every benchmark binary (build/bench/cw_bench_*), or only those matching BENCH=pattern.
BENCH ?= *
bench: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS) --target benchmarks
	@for b in $(BUILD_DIR)/bench/cw_bench_$(BENCH); do \
	  echo "== $$b"; $$b --benchmark_repetitions=5 --benchmark_report_aggregates_only=true $(ARGS) || exit 1; \
	done

SOAK_MINUTES ?= 30
soak: build
	@$(BUILD_DIR)/game/clearway soak --minutes $(SOAK_MINUTES) $(ARGS)

# libFuzzer with address and undefined-behaviour sanitizers: clang instruments every library the targets use.
FUZZ_SECONDS ?= 60
fuzz: setup
	@cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DCW_FUZZ=ON \
	  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" >/dev/null
	@cmake --build build-fuzz -j$(JOBS) --target fuzzers
	@bash scripts/fuzz.sh build-fuzz $(FUZZ_SECONDS) $(JOBS)

clean:
	rm -rf build build-asan build-fuzz
