# Thin wrapper: set-up, build, run, test. All real logic lives in CMake and scripts/.
#   make run              install missing packages, build Release into build/, start clearway
#   make test             same set-up, then the whole suite with ctest
#   make test SANITIZE=1  address + undefined sanitizers, asserts on, into build-asan/ (unit tests)
#   make bench            ECS micro-benchmarks (not part of make test)
JOBS ?= 2
ifeq ($(SANITIZE),1)
  BUILD_DIR ?= build-asan
  CMAKE_ARGS += -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCW_SANITIZE=ON -DCW_ASSERTS=ON
  CTEST_ARGS += -L unit
else
  BUILD_DIR ?= build
  CMAKE_ARGS += -DCMAKE_BUILD_TYPE=Release
endif

.PHONY: all setup configure build run test bench clean
all: build

setup:
	@bash scripts/setup-deps.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_ARGS) -DCW_WERROR=ON >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS)

run: build
	@bash scripts/run.sh $(BUILD_DIR)/game/clearway $(ARGS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) $(CTEST_ARGS)

bench: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS) --target cw_bench_ecs
	@$(BUILD_DIR)/tests/bench/cw_bench_ecs --benchmark_repetitions=5 --benchmark_report_aggregates_only=true $(ARGS)

clean:
	rm -rf build build-asan
