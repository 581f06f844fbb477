# Everything runs from a virtual environment in .venv, created from the package registries on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
BENCH_STAMP := $(VENV)/.installed-bench

.PHONY: run test check fuzz bench bench-quick clean

run: $(STAMP)
	$(BIN)/rnea solve robots/rrr.yaml

# The benchmark's smoke run first (a few seconds), so that pytest's summary is the last line.
test: $(STAMP)
	$(MAKE) --no-print-directory bench-quick
	$(BIN)/python -m pytest

# Guard the robot models: every expect: block in robots/ must still hold (JUnit report for CI).
check: $(STAMP)
	mkdir -p build
	$(BIN)/rnea check robots/*.yaml --junit build/junit-robots.xml

# The fuzz suites with many random examples (docs/reliability.md).
fuzz: $(STAMP)
	HYPOTHESIS_PROFILE=fuzz $(BIN)/python -m pytest tests/test_fuzz_spec.py tests/test_fuzz_readers.py

# Full benchmark (minutes): rnea_cli vs Pinocchio and the Robotics Toolbox, N = 1 … 1 000 000,
# then the command line's start-up; writes bench/results/results.md, results.json, rnea_bench.png
# and startup.md, startup.json.
bench: $(BENCH_STAMP)
	$(BIN)/python bench/bench_rnea.py
	$(BIN)/python bench/bench_startup.py

# CI-sized: small N, few repeats, no Robotics Toolbox or matplotlib needed; checks agreement too.
bench-quick: $(STAMP)
	$(BIN)/python bench/bench_rnea.py --quick --out $(VENV)/bench-quick
	$(BIN)/python bench/bench_startup.py --quick --out $(VENV)/bench-quick

# Reinstall when the project's dependencies change.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,fast]'
	# Byte code for the package, as pip writes it for a regular install: an editable install has none,
	# and where PYTHONDONTWRITEBYTECODE is set every command would compile rnea_cli again (~25 ms).
	$(BIN)/python -m compileall -q rnea_cli
	touch $(STAMP)

$(BENCH_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test,fast,bench]'
	touch $(BENCH_STAMP)

clean:
	rm -rf $(VENV) .pytest_cache build *.egg-info
