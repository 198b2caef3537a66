# LabPanel: `make run` opens the app, `make test` runs every test headless.
# Both create the virtual environment in .venv on first use.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test bench lint clean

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

# The import contracts of pyproject.toml (layers, no Qt below widgets, no bare layer names, no cycles)
lint: $(STAMP)
	$(BIN)/python -m pytest -q tests/test_layering.py

bench: $(STAMP)
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m benchmarks

clean:
	rm -rf $(VENV) build *.egg-info
