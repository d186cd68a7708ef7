# Quick start:  make demo   |   make test
# Both create .venv if missing, install the pinned Python packages, build the Rust extension
# (maturin, abi3) into it and run.

VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.deps-stamp
export PYO3_PYTHON := $(abspath $(PY))
export PIP_DISABLE_PIP_VERSION_CHECK := 1
# pytest-xdist workers: the tests are mostly single-threaded compiles and episodes, so two
# workers keep both cores of a CI machine busy
PYTEST_WORKERS ?= 2

.PHONY: demo test ext cargo-test pytest lint bench-env figures wheel device-wheels clean

$(PY):
	python3 -m venv $(VENV)

$(STAMP): requirements.txt | $(PY)
	$(PY) -m pip install -q -r requirements.txt
	touch $(STAMP)

# Build the pyo3 extension into jax_env/ and install `grasparl` into the venv (pip runs
# maturin; editable, so the tests and the command always run this source tree).
ext: $(STAMP)
	$(PY) -m pip install -q --no-deps --no-build-isolation -e .

demo: ext
	$(VENV)/bin/grasparl demo

test: ext cargo-test pytest

# --release: the extension's build (pip → maturin, release profile) has already compiled the
# dependencies (rerun, clarabel, plotters, ...) there, so the tests rebuild only the crates
# whose features differ instead of a second, debug build of everything
cargo-test: $(STAMP)
	LD_LIBRARY_PATH=$$($(PY) -c 'import sysconfig; print(sysconfig.get_config_var("LIBDIR"))') \
	  cargo test --workspace --release --quiet

pytest: ext
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --durations=12 tests

lint: $(STAMP)
	cargo clippy --workspace --all-targets --release -- -D warnings

bench-env: ext
	$(VENV)/bin/grasparl bench env --batch 16,64,256 --backend native --reference
	$(VENV)/bin/grasparl bench env --batch 16,64 --backend mjx --steps 20

figures: ext
	$(VENV)/bin/grasparl figure patterns --out docs/patterns.png

# An abi3 wheel (Python >= 3.11) for machines without a Rust toolchain, e.g. the GPU host.
wheel: $(STAMP)
	$(VENV)/bin/maturin build --release --out wheels

# .whl for a device call (docs/results/device_setup.sh installs it there): this tree's wheel and
# the cp312 wheels the GPU machine lacks: mujoco, mujoco-mjx and brax at requirements.txt's pins,
# and three of their dependencies it lacks too. Rebuild after any change: the device runs this
# wheel's code on the tree's configs.
DEVICE_WHEELS := $(shell grep -E '^(mujoco|mujoco-mjx|brax)==' requirements.txt) trimesh==5.2.5 glfw==2.11.1 websockets==17.4
device-wheels: wheel
	rm -rf .whl && mkdir -p .whl && cp wheels/grasparl_mjx-*.whl .whl/
	$(PY) -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 --implementation cp \
	  --platform manylinux_2_28_x86_64 --platform manylinux_2_27_x86_64 --platform manylinux_2_17_x86_64 \
	  --platform manylinux2014_x86_64 --platform manylinux1_x86_64 -d .whl $(DEVICE_WHEELS)

clean:
	rm -rf $(VENV) target wheels .whl
