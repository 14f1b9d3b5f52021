# The README's two commands. Each installs what it needs first (Debian packages only).
BUILD      ?= build
TEST_BUILD ?= build-test
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build run test bench clean

all: build

deps:
	@bash scripts/install-deps.sh

# Release build for running.
build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/bin/cellguard run

# Sanitizer build (ASan + UBSan), warnings as errors, whole suite through ctest.
test: deps
	@cmake -S . -B $(TEST_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCELLGUARD_SANITIZE=ON \
	  -DCELLGUARD_WERROR=ON -DCELLGUARD_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(TEST_BUILD) -j $(JOBS)
	cd $(TEST_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 1200

bench: build
	./$(BUILD)/bin/cellguard bench

clean:
	rm -rf $(BUILD) $(TEST_BUILD)
