# sedsph: the two commands (make run, make test) and the developer targets.
# Debian 12 packages the project needs; `make deps` installs the missing ones (as root).
DEB_PACKAGES := cmake g++ make libtomlplusplus-dev libcli11-dev libgtest-dev libbenchmark-dev libboost-dev \
                python3-numpy python3-matplotlib python3-meshio clang-format
BUILD := build
JOBS ?= $(shell nproc)
PY := /usr/bin/python3
DEFAULT_CASE := cases/granular_collapse.toml

# Extra packages for the fuzzing and ThreadSanitizer targets (clang, its runtimes, LLVM OpenMP).
SANITIZER_PACKAGES := clang libclang-rt-14-dev libomp-14-dev
FUZZ_SECONDS ?= 60

PREFIX ?= /usr/local

.PHONY: all deps deps-sanitizers configure build build-program install run test casefile format validate validate-full bench bench-full check-asan check-tsan fuzz clean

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

deps-sanitizers: deps
	@$(MAKE) --no-print-directory deps DEB_PACKAGES="$(SANITIZER_PACKAGES)"

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

# Everything: the program, the tests and the benchmarks.
build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The program alone (what `make run` and `make install` need).
build-program: configure
	cmake --build $(BUILD) -j $(JOBS) --target sedsph

# PREFIX/bin/sedsph and sedsph-tools, PREFIX/share/sedsph/{cases,data,docs,tools}.
install: build-program
	cmake --install $(BUILD) --prefix $(PREFIX)

# The default case, its analysis and figures.
run: build-program
	$(BUILD)/sedsph run $(DEFAULT_CASE) --out runs/default --force
	$(PY) tools/analyze_collapse.py runs/default

test: build
	cd $(BUILD) && ctest --output-on-failure -j 2 --timeout 1500

# docs/CASEFILE.md's key tables from the key declarations (CTest casefile_keys checks them).
casefile: build
	$(PY) tools/casefile_keys.py $(BUILD)/sedsph docs/CASEFILE.md --write

# Apply .clang-format to every tracked C++ file (`make test` fails on an unformatted one).
format: deps
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

# Every validation case at the resolutions docs/VALIDATION.md quotes (about 15 min on 2 cores);
# the results file docs/results/validation.json, then the tables of README and VALIDATION from it.
validate: build
	$(PY) tools/validate.py --sedsph $(BUILD)/sedsph --tests $(BUILD)/tests --out docs/results/validation.json
	$(PY) tools/doc_tables.py

# The long resolutions too: Spinewine at dx = 0.005 m, the Bingham channel at 30 and 40 across,
# the collapse at dx = 0.001 m, and what the speed-only approximations change (bench/approximations.py,
# docs/results/approximations.json); about 75 min on 2 cores.
validate-full: build
	$(PY) tools/validate.py --sedsph $(BUILD)/sedsph --tests $(BUILD)/tests --out docs/results/validation.json --full
	$(PY) bench/approximations.py --sedsph $(BUILD)/sedsph --json docs/results/approximations.json
	$(PY) tools/doc_tables.py

# The micro-benchmarks, the cases cut short (docs/results/bench.json) and what each option costs
# (docs/results/options.json), the default threads on shared cores (docs/results/shared_cores.json),
# then the tables of docs/PERFORMANCE.md (about 15 min).
bench: build
	$(BUILD)/bench/sedsph_micro_bench --benchmark_out=$(BUILD)/micro_bench.json --benchmark_out_format=json
	$(PY) bench/run_cases.py --sedsph $(BUILD)/sedsph --json docs/results/bench.json
	$(PY) bench/options.py --sedsph $(BUILD)/sedsph --json docs/results/options.json
	$(PY) bench/shared_cores.py --sedsph $(BUILD)/sedsph --json docs/results/shared_cores.json
	$(PY) tools/doc_tables.py

# The comparison cases to their end times on 1 and 2 threads (about 12 min), then the README's
# performance table from docs/results/bench_full.json and bench/peers.json.
bench-full: build
	$(PY) bench/run_cases.py --sedsph $(BUILD)/sedsph --json docs/results/bench_full.json --threads 2 1 --full \
	  --only sphysics_case1 dsph_val2d granular_collapse
	$(PY) tools/doc_tables.py

# The unit tests under AddressSanitizer + UBSan (any report fails them); .ci/run runs it before
# `make test`. (-O0: at -O1 GCC takes over ten minutes on the force pass's templates.)
check-asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug \
	  -DSEDSPH_SANITIZE=ON -DSEDSPH_BENCH=OFF
	cmake --build build-asan -j $(JOBS) --target unit_tests
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  OMP_NUM_THREADS=2 build-asan/tests/unit_tests

# ThreadSanitizer over the OpenMP loops: clang with LLVM's OpenMP and its Archer tool, which tells
# TSan about OpenMP's synchronisation (GCC's libgomp is not instrumented and gives false reports).
check-tsan: deps-sanitizers
	cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSEDSPH_TSAN=ON \
	  -DSEDSPH_BENCH=OFF -DOpenMP_CXX_FLAGS=-fopenmp=libomp -DOpenMP_CXX_LIB_NAMES=omp \
	  -DOpenMP_omp_LIBRARY=/usr/lib/llvm-14/lib/libomp.so
	cmake --build build-tsan -j $(JOBS) --target unit_tests sedsph
	export OMP_NUM_THREADS=2 OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so TSAN_OPTIONS='halt_on_error=1 ignore_noninstrumented_modules=1'; \
	  build-tsan/tests/unit_tests --gtest_filter='Operators.*:NeighbourGrid.*:NeighbourList.*:Threads.ParallelPermutation*:Threads.StripeDealer*:Threads.BalancedLoop*' && \
	  build-tsan/sedsph run cases/granular_collapse.toml --out build-tsan/run --force -q \
	    --set numerics.dx=0.004 --set run.end_time=0.01 --threads 2 && \
	  build-tsan/sedsph run cases/dambreak_koshizuka.toml --out build-tsan/run_ko --force -q --threads 2 \
	    --set numerics.dx=0.00365 --set 'fluid.0.min=[0.001825,0.001825]' --set 'fluid.0.max=[0.147825,0.293825]' \
	    --set run.end_time=0.002 --set 'numerics.velocity_gradient="lagged"' && \
	  build-tsan/sedsph run cases/spinewine_dambreak.toml --out build-tsan/run_sw --force -q --threads 2 \
	    --set numerics.dx=0.02 --set 'fluid.0.min=[0.01,0.01]' --set 'fluid.0.max=[5.99,0.11]' \
	    --set 'fluid.1.min=[0.01,0.11]' --set 'fluid.1.max=[3.01,0.46]' --set run.end_time=0.005 && \
	  build-tsan/sedsph run cases/spinewine_dambreak.toml --out build-tsan/run_sw5 --force -q --threads 2 \
	    --set run.end_time=0.0001 && \
	  build-tsan/sedsph run bench/cases/dambreak_sphysics_case1.toml --out build-tsan/run_sph --force -q --threads 2 \
	    --set run.end_time=0.002
	@# (Spinewine at the case's dx: over 20,000 unknowns, the solve's loops run in parallel; the
	@# SPHysics2D case: the force pass in the lanes, with the stripes dealt among the threads)
	@# the canary: the same set-up must report a deliberate race
	clang++ -fsanitize=thread -fopenmp=libomp -g tests/sanitizers/tsan_canary.cpp -o build-tsan/tsan_canary \
	  -L/usr/lib/llvm-14/lib -Wl,-rpath,/usr/lib/llvm-14/lib
	@if OMP_NUM_THREADS=2 OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so \
	  TSAN_OPTIONS='halt_on_error=1 ignore_noninstrumented_modules=1' build-tsan/tsan_canary > /dev/null 2>&1; then \
	  echo "check-tsan: ThreadSanitizer missed the deliberate race in tests/sanitizers/tsan_canary.cpp"; exit 1; \
	else echo "check-tsan: the deliberate race of the canary was reported, the solver's loops were clean"; fi

# Coverage-guided fuzzing of the case parser for FUZZ_SECONDS, seeded with the cases and the
# hostile corpus; crashing inputs land in build-fuzz/crashes/.
fuzz: deps-sanitizers
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSEDSPH_FUZZ=ON \
	  -DSEDSPH_BENCH=OFF -DOpenMP_CXX_FLAGS=-fopenmp=libomp -DOpenMP_CXX_LIB_NAMES=omp \
	  -DOpenMP_omp_LIBRARY=/usr/lib/llvm-14/lib/libomp.so
	cmake --build build-fuzz -j $(JOBS) --target fuzz_case_parser
	mkdir -p build-fuzz/corpus build-fuzz/crashes
	cp cases/*.toml tests/hostile/*.toml build-fuzz/corpus/
	build-fuzz/fuzz_case_parser build-fuzz/corpus -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1

clean:
	rm -rf $(BUILD) build-asan build-tsan build-fuzz
