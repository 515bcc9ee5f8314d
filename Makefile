# agr-assist — one virtual environment in .venv, everything installed from the registries.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.agr-installed
NATIVE  := $(shell find native -type f 2>/dev/null) pyproject.toml
JOBS    ?= 2

.PHONY: demo test test-all lint bench install clean

demo: $(STAMP)  ## set up, then run the paper's scenario on the default world
	$(BIN)/agr demo

test: $(STAMP)  ## set up, then run lint, type checks and the default test suite
	$(MAKE) lint
	$(BIN)/python -m pytest -n $(JOBS) -m "not slow" tests

test-all: test  ## the default suite plus the slow end-to-end tests
	$(BIN)/python -m pytest -n $(JOBS) -m slow tests

lint: $(STAMP)
	$(BIN)/ruff check app plugins robot perception worlds tests
	$(BIN)/ruff format --check app plugins robot perception worlds tests
	@# mypy sees the packages under the names they are installed as (agr.app, agr.plugins, ...)
	@mkdir -p build/typecheck/agr
	@for d in app plugins robot perception worlds; do ln -sfn ../../../$$d build/typecheck/agr/$$d; done
	@ln -sfn ../../../native/bindings/_native.pyi build/typecheck/agr/_native.pyi
	cd build/typecheck && ../../$(BIN)/mypy --config-file ../../pyproject.toml -p agr

bench: $(STAMP)
	$(BIN)/agr bench speed
	$(BIN)/agr bench figure

install: $(STAMP)

$(STAMP): $(NATIVE)
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[sim,perception,tree,dashboard,cluster,test,lint]"
	touch $@

clean:
	rm -rf build dist $(VENV) .pytest_cache .mypy_cache .ruff_cache
