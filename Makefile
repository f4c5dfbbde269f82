# pmbc: the two entry points of the README's quick start, and a few helpers.
#   make run   installs what is missing, builds, and runs the main job
#   make test  installs what is missing, builds, and runs the whole test suite
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: all deps build run test bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j$(JOBS)

run: build
	@bash scripts/main-job.sh $(BUILD_DIR)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS)

bench: build
	$(BUILD_DIR)/benchmarks/bm_closed_loop
	$(BUILD_DIR)/benchmarks/bm_estimator

clean:
	rm -rf $(BUILD_DIR)
