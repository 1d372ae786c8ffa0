# Set-up and everyday commands. `make demo` and `make test` work on a fresh Debian 12 machine:
# they install the missing Debian packages (the one list below), configure in Release, build,
# then run the demo or the whole test suite.

BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

# Every Debian package the project needs to build, test and benchmark.
DEBIAN_PACKAGES := \
  cmake g++ make pkg-config python3 python3-pykdl clang-format \
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib \
  libeigen3-dev liburdfdom-dev libconsole-bridge-dev \
  libbullet-dev libbullet-extras-dev libfcl-dev libccd-dev libassimp-dev libmeshoptimizer-dev libqhull-dev \
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  gnuplot-nox clang libclang-rt-14-dev \
  nodejs chromium \
  slurm-wlm munge
# `make bench` only: the MuJoCo peer of the closed loop (BM_MuJoCoPeerTick).
BENCH_PACKAGES := libmujoco-dev
# npm: Debian's package, unless an npm is there already (NodeSource's nodejs ships its own and
# conflicts with Debian's npm package).
DEBIAN_PACKAGES += $(if $(shell command -v npm),,npm)

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

SANITIZE_BUILD_DIR ?= build-sanitize
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build demo test test-unit test-scenario test-cluster test-sanitize \
  fuzz bench format format-check clean python python-install test-python

all: build

deps:
	@missing=""; \
	for p in $(DEBIAN_PACKAGES) $(EXTRA_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The paper's avoidance experiment, projected against unprojected (outputs in out/). Builds the
# nsq binary alone, not the tests.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target nsq
	$(BUILD_DIR)/app/nsq compare scenarios/paper/fig5_approach_link4.yaml

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The Python module `nsq` (pybind11) for Debian's /usr/bin/python3, in $(BUILD_DIR)/app/python:
# PYTHONPATH=$(BUILD_DIR)/app/python /usr/bin/python3 -c "import nsq". python-install puts it in
# that interpreter's site-packages (/usr/local/lib/python3.11/dist-packages).
python: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target nsq_python

python-install: python
	cmake --install $(BUILD_DIR) --component python

test-python: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) -L python

test-unit: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) -L unit

test-scenario: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) -L scenario

test-cluster: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -L cluster

# Every unit and scenario test built with AddressSanitizer and UndefinedBehaviorSanitizer
# (g++, -O1, its own build folder). A finding aborts the test that made it.
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DNSQ_SANITIZE=ON \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_BUILD_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp ctest --test-dir $(SANITIZE_BUILD_DIR) --output-on-failure -j $(JOBS) -L 'unit|scenario'

# libFuzzer (clang, AddressSanitizer), one target after the other, FUZZ_SECONDS each, one job:
# the scenario reader on text, the sweep reader and its variants, obstacle meshes, the URDF
# loader (tests/fuzz/run.sh). Seeds are tests/fuzz/corpus/<target>/ (committed, small),
# dictionaries tests/fuzz/*.dict; the corpora grow in $(FUZZ_BUILD_DIR)/corpus/ and anything
# found is written to $(FUZZ_BUILD_DIR)/findings/ (the target fails). Each run ends with
# libFuzzer's final stats (stat::average_exec_per_sec).
FUZZ_TARGETS ?= scenario_text sweep mesh urdf
fuzz: deps
	CXX=clang++ cmake -S . -B $(FUZZ_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNSQ_FUZZ=ON \
	  -DNSQ_BUILD_TESTS=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	tests/fuzz/run.sh $(FUZZ_BUILD_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# Google Benchmark suite (tests/bench), Release, five repetitions of each benchmark (their
# median is what README "Performance" quotes), results in $(BUILD_DIR)/bench.json. It also
# installs MuJoCo (BENCH_PACKAGES) and first checks that the MuJoCo peer does our tick's work
# (mujoco_peer_test).
bench: EXTRA_PACKAGES := $(BENCH_PACKAGES)
bench: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DNSQ_BUILD_BENCHMARKS=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD_DIR) -j $(JOBS) --target nsq_bench mujoco_peer_test
	$(BUILD_DIR)/tests/bench/mujoco_peer_test
	$(BUILD_DIR)/tests/bench/nsq_bench --benchmark_repetitions=5 --benchmark_display_aggregates_only=true \
	  --benchmark_out=$(BUILD_DIR)/bench.json --benchmark_out_format=json

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check:
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_BUILD_DIR) $(FUZZ_BUILD_DIR)
