# The commands the README gives. `make test` builds .venv from pyproject.toml when needed.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: setup quickstart test test-slow lint format bench clean

$(BIN)/liqsim: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[test]"
	touch $@

setup: $(BIN)/liqsim

quickstart: setup
	$(BIN)/liqsim run configs/quickstart.yaml

test: setup
	$(BIN)/python -m pytest

test-slow: setup
	$(BIN)/python -m pytest -m slow

lint: setup
	$(BIN)/ruff check liqsim tests scripts
	$(BIN)/ruff format --check liqsim tests scripts

format: setup
	$(BIN)/ruff format liqsim tests scripts
	$(BIN)/ruff check --fix liqsim tests scripts

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
