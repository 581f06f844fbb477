# Everything runs from a virtual environment in .venv, created from the package registries on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: run test check clean

run: $(STAMP)
	$(BIN)/rnea solve robots/rrr.yaml

test: $(STAMP)
	$(BIN)/python -m pytest

# Guard the robot models: every expect: block in robots/ must still hold (JUnit report for CI).
check: $(STAMP)
	mkdir -p build
	$(BIN)/rnea check robots/*.yaml --junit build/junit-robots.xml

# Reinstall when the project's dependencies change.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

clean:
	rm -rf $(VENV) .pytest_cache build *.egg-info
