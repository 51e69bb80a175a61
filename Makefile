# sedsph: the two commands (make run, make test) and the developer targets.
# Debian 12 packages the project needs; `make deps` installs the missing ones (as root).
DEB_PACKAGES := cmake g++ make libtomlplusplus-dev libcli11-dev libgtest-dev libbenchmark-dev \
                python3-numpy python3-matplotlib python3-meshio
BUILD := build
JOBS ?= $(shell nproc)
PY := /usr/bin/python3
DEFAULT_CASE := cases/granular_collapse.toml

.PHONY: all deps build run test bench check-asan clean

all: build

deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else \
	    echo "missing Debian packages; run:"; echo "  sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

# The default case, its analysis and figures.
run: build
	$(BUILD)/sedsph run $(DEFAULT_CASE) --out runs/default --force
	$(PY) tools/analyze_collapse.py runs/default

test: build
	cd $(BUILD) && ctest --output-on-failure -j 2 --timeout 1500

bench: build
	$(BUILD)/bench/sedsph_micro_bench --benchmark_out=$(BUILD)/micro_bench.json --benchmark_out_format=json
	$(PY) bench/run_cases.py --sedsph $(BUILD)/sedsph --json $(BUILD)/case_bench.json

check-asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSEDSPH_SANITIZE=ON -DSEDSPH_BENCH=OFF
	cmake --build build-asan -j $(JOBS) --target unit_tests
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 build-asan/tests/unit_tests

clean:
	rm -rf $(BUILD) build-asan
