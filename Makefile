# The commands the README gives. `make test` builds .venv from pyproject.toml when needed.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: setup quickstart test test-slow lint format bench clean reproduce-scene-a reproduce-scene-b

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

# Scene A reproduction (docs/reproduction/scene_a.md): the threshold, stiffness and front
# sweeps and the full-stiffness threshold study with --resume (~13 h in all; rerun to
# continue), then the report. WORKERS=2 runs two cases
# at once; ARGS=--report-only rebuilds the report from the results already in runs/.
WORKERS ?= 1
reproduce-scene-a: setup
	$(BIN)/python scripts/reproduce_scene_a.py --workers $(WORKERS) $(ARGS)

# Scene B reproduction (docs/reproduction/scene_b.md): configs/sweep_scene_b.yaml at
# `fidelity: fast` with --resume (~20-40 min a case, 20 cases; rerun to continue), then the
# report and docs/reproduction/scene_b_summary.csv. ARGS=--report-only skips the sweep.
reproduce-scene-b: setup
	$(BIN)/python scripts/reproduce_scene_b.py --workers $(WORKERS) $(ARGS)

lint: setup
	$(BIN)/ruff check liqsim tests scripts
	$(BIN)/ruff format --check liqsim tests scripts

format: setup
	$(BIN)/ruff format liqsim tests scripts
	$(BIN)/ruff check --fix liqsim tests scripts

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
	rm -rf "$${XDG_CACHE_HOME:-$$HOME/.cache}/liqsim/numba"  # compiled kernels (liqsim/_kernel_cache.py)
