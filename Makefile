# LabPanel: `make run` opens the app, `make test` runs every test headless (and checks the wheel),
# `make test-fast` the tests not marked slow, for the edit-test loop.
# All create the virtual environment in .venv on first use.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test test-fast wheel-check bench lint clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV) || python3 -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	$(BIN)/labpanel precompile
	@touch $(STAMP)

run: $(STAMP)
	$(BIN)/labpanel

test: $(STAMP)
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m pytest -q
	$(MAKE) --no-print-directory wheel-check

test-fast: $(STAMP)
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m pytest -q -m "not slow"

# Build the wheel, install it in a clean virtual environment, run and screenshot dc_motor from it.
wheel-check: $(STAMP)
	bash .ci/wheel-check $(BIN)/python

# The import contracts of pyproject.toml (layers, no Qt below widgets, no bare layer names, no cycles)
lint: $(STAMP)
	$(BIN)/python -m pytest -q tests/test_layering.py

bench: $(STAMP)
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m benchmarks

clean:
	rm -rf $(VENV) build *.egg-info
