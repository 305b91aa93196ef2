# thinwall: the two quickstart commands (`make demo`, `make test`) and what they stand on.
# Every target first installs what is missing (Debian packages, a local .venv with the Python
# package), so both work on a fresh Debian 12 machine as root; a second run redoes nothing.
# The Python dependencies (numpy, matplotlib, pytest) come from Debian too: the .venv sees the
# system site-packages and the package is installed editable without touching the network.

APT_PACKAGES := g++ cmake ninja-build pkg-config git python3 python3-venv python3-dev \
  libgtest-dev libeigen3-dev libfcl-dev libccd-dev liburdfdom-dev libassimp-dev \
  libsuitesparse-dev libopenblas-dev libnanoflann-dev libembree-dev libtbb-dev libcgal-dev \
  nlohmann-json3-dev libqhull-dev ccache clang-14 libclang-rt-14-dev \
  python3-numpy python3-matplotlib python3-pytest python3-setuptools python3-wheel \
  python3-scipy python3-h5py python3-yaml python3-tqdm python3-distributed
PYTHON_FOR_VENV ?= /usr/bin/python3
VENV := .venv
BUILD := build
BUILD_ASAN := build-asan
# Seconds each libFuzzer target runs in `make fuzz` (CI: 60; see docs/fuzzing.md).
FUZZ_SECONDS ?= 60
JOBS ?= 2
# Slow physics validations and the YCB remeshing sweep are not repeated under the sanitizers
# (they run in the normal build).
ASAN_EXCLUDE ?= validation|benchmark|Ycb

# OpenBLAS's kernel for this CPU, set for every recipe (ctest, the CLI, pytest) when OpenBLAS's
# own choice here would be a generic one (issue 9; empty, and nothing set, otherwise).
BLAS_CORE := $(shell $(PYTHON_FOR_VENV) python/thinwall/_blas_core.py 2>/dev/null)
ifneq ($(BLAS_CORE),)
export OPENBLAS_CORETYPE := $(BLAS_CORE)
endif

.PHONY: demo test blas-core setup apt venv build build-asan fuzz test-c test-asan test-python clean

# The whole chain on the built-in bottle: stiffness map, scores, best grasps, Fig. 1-style PNG.
demo: setup build
	$(VENV)/bin/thinwall demo --png out/demo_bottle.png

test: setup build test-c test-asan test-python

setup: apt venv

# What every recipe sees of the BLAS kernel choice above (tests/python/test_blas.py).
blas-core:
	@echo "OPENBLAS_CORETYPE=$$OPENBLAS_CORETYPE"

apt:
	@missing=$$(for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:" $$missing; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

venv: $(VENV)/.installed

$(VENV)/.installed: python/pyproject.toml
	grep -qs 'include-system-site-packages = true' $(VENV)/pyvenv.cfg || \
	  { rm -rf $(VENV) && $(PYTHON_FOR_VENV) -m venv --system-site-packages $(VENV); }
	$(VENV)/bin/python -m pip install -q --no-index --no-build-isolation --no-deps -e python
	touch $@

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release

build: $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

# The sanitizer build: clang 14, ASan + UBSan, the tests and the libFuzzer targets in one tree
# (the library carries the fuzzer coverage instrumentation, which the tests simply ignore), so
# `make test` and `make fuzz` compile the library once more, not twice.
$(BUILD_ASAN)/build.ninja:
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(BUILD_ASAN) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTW_FUZZ=ON

build-asan: $(BUILD_ASAN)/build.ninja
	cmake --build $(BUILD_ASAN) -j $(JOBS)

# The CI fuzz targets (or FUZZ_TARGETS) for FUZZ_SECONDS each on their seed corpora; a finding
# fails (tests/fuzz/run.sh).
FUZZ_TARGETS ?=
fuzz: apt build-asan
	FUZZ_SECONDS=$(FUZZ_SECONDS) tests/fuzz/run.sh $(BUILD_ASAN) $(FUZZ_TARGETS)

test-c: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-asan: build-asan
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  ctest --test-dir $(BUILD_ASAN) --output-on-failure -j $(JOBS) -E '$(ASAN_EXCLUDE)'

test-python: build venv
	$(VENV)/bin/python -m pytest -q tests/python

clean:
	rm -rf $(BUILD) $(BUILD_ASAN)
