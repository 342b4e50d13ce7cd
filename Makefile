# dynswim: `make swim` runs the default dry run on the twin, `make test` lints and tests.
# Both install from the committed lock (uv.lock, hashes included) with uv, itself pinned by
# hash in .ci/uv.txt: the same versions on any day. `make lock` refreshes the lock;
# `make test-latest` runs the tests against the newest releases, in a throwaway environment.
PYTHON ?= python3
# another interpreter gets its own environment: `make test PYTHON=python3.12` -> .venv-python3.12
VENV ?= $(if $(filter python3,$(PYTHON)),.venv,.venv-$(notdir $(PYTHON)))
BIN := $(VENV)/bin
UV := $(BIN)/uv
# uv syncs into this venv, never downloads an interpreter, keeps packages it did not install
export UV_PROJECT_ENVIRONMENT := $(abspath $(VENV))
export UV_PYTHON_DOWNLOADS := never
SYNC := $(UV) sync --frozen --inexact --python $(BIN)/python
PYTEST_ARGS ?=
# the same lock in the standard format (PEP 751) for tools other than uv, every extra in it
PYLOCK = $(UV) export --frozen --quiet --no-header --format pylock.toml --all-extras --no-emit-project
# pytest-xdist workers: one a core (`auto`); the modules that share runs each stay on one
# worker (tests/conftest.py SHARED_RUNS, `--dist loadgroup`)
PYTEST_WORKERS ?= auto

.PHONY: swim test lint pytest bench docs lock test-latest clean

$(UV): .ci/uv.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --require-hashes -r .ci/uv.txt
	touch $(UV)

# a dry run needs the core only (no plotting, video or cluster extras)
$(VENV)/.core-stamp: pyproject.toml uv.lock $(UV)
	$(SYNC) --quiet
	touch $@

# the tests need every extra and the pinned dev tools
$(VENV)/.dev-stamp: pyproject.toml uv.lock $(UV)
	$(SYNC) --quiet --extra dev
	touch $@

swim: $(VENV)/.core-stamp
	$(BIN)/dynswim swim

lint: $(VENV)/.dev-stamp
	$(UV) lock --check --quiet || { echo "uv.lock does not match pyproject.toml: run make lock"; exit 1; }
	$(PYLOCK) | cmp -s - pylock.toml || { echo "pylock.toml does not match uv.lock: run make lock"; exit 1; }
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/lint-imports
	$(BIN)/python tests/import_cycles.py

# the tests and every process they start keep their bytecode in the environment, written even
# where PYTHONDONTWRITEBYTECODE is set (as in many containers): else each of them compiles the
# dependencies' and the project's sources again (~3 s a worker's collection, ~1 s an import of
# matplotlib or dask distributed); nothing is written beside the sources
pytest: $(VENV)/.dev-stamp
	PYTHONDONTWRITEBYTECODE= PYTHONPYCACHEPREFIX=$(abspath $(VENV))/pycache \
	    $(BIN)/pytest -q -n $(PYTEST_WORKERS) --dist loadgroup --durations=15 $(PYTEST_ARGS)

test: lint pytest

bench: $(VENV)/.dev-stamp
	$(BIN)/python bench/twin_speed.py
	$(BIN)/python bench/bus_cycle.py
	$(BIN)/python bench/sweep_scaling.py

# the config reference, generated from the pydantic schema (tests/test_docs.py checks it)
docs: $(VENV)/.core-stamp
	$(BIN)/python -m controller.config.reference > docs/config.md.tmp || { rm -f docs/config.md.tmp; exit 2; }
	mv docs/config.md.tmp docs/config.md

# the newest releases that pyproject.toml allows, the pinned dev tools and MuJoCo's minor included
lock: $(UV)
	$(UV) lock --upgrade
	$(PYLOCK) -o pylock.toml

# a throwaway environment from the newest releases of everything (pins of the dev tools and of
# MuJoCo lifted), then the same lint and tests: an upstream break is seen before it lands
LATEST := $(shell mktemp -u /tmp/dynswim-latest.XXXXXX)
test-latest:
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install --quiet --disable-pip-version-check --require-hashes -r .ci/uv.txt
	printf '%s\n' mujoco mypy ruff import-linter types-PyYAML types-pyserial > $(LATEST)/overrides.txt
	$(LATEST)/bin/uv pip install --quiet --python $(LATEST)/bin/python --upgrade \
	    --override $(LATEST)/overrides.txt -e '.[dev]'
	touch $(LATEST)/.dev-stamp
	$(LATEST)/bin/uv pip list --python $(LATEST)/bin/python | grep -iE '^(mujoco|numpy|numba|mypy|ruff|import-linter|pydantic|pytest) '
	status=0; $(MAKE) --no-print-directory test VENV=$(LATEST) || status=$$?; \
	    rm -rf $(LATEST); \
	    if [ $$status -ne 0 ]; then echo "test-latest: the newest releases break the build (above)"; fi; \
	    exit $$status

# the compiled kernels' one cache (twin/kernels/__init__.py), a directory per kernel source
# under $NUMBA_CACHE_DIR (only dynswim's are removed), else all of dynswim's own numba cache
KERNEL_CACHE := $(if $(NUMBA_CACHE_DIR),"$(NUMBA_CACHE_DIR)"/dynswim-kernels-*,\
	"$(or $(XDG_CACHE_HOME),$(HOME)/.cache)/dynswim/numba")

# what the build and the tests made; never runs/ (the results of your runs)
clean:
	rm -rf .venv .venv-* .pytest_cache .mypy_cache .ruff_cache .import_linter_cache .hypothesis
	rm -rf $(KERNEL_CACHE)
