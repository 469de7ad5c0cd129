# Everything a newcomer needs: `make demo` and `make test` on a machine with Python >= 3.11 and make.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed

.PHONY: demo study-demo test test-fast lint format bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	# compile the real-time kernels into numba's cache now, not inside the first run (once per install)
	$(PY) -m offhighway.realtime.warm
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/offhighway vehicle show
	-$(VENV)/bin/offhighway validate --maneuver all --out out/validation
	@echo "report: out/validation/report.html  (summary: out/validation/summary.json)"

# a small version of the bundled example study (40 trials, two local workers) and its report
study-demo: $(STAMP)
	mkdir -p out/study-demo
	$(VENV)/bin/offhighway study run examples/front_axle_comfort.toml --trials 40 --workers 2 \
		--storage sqlite:///out/study-demo/study.db
	$(VENV)/bin/offhighway study report examples/front_axle_comfort.toml --storage sqlite:///out/study-demo/study.db \
		--out out/study-demo
	$(VENV)/bin/offhighway study best examples/front_axle_comfort.toml --storage sqlite:///out/study-demo/study.db \
		--out out/study-demo/best.toml
	@echo "report: out/study-demo/report.html  (best design: out/study-demo/best.toml)"

# the suite runs on every core (pytest-xdist; PYTEST_WORKERS=0 runs it in this process) and names its
# slowest tests at the end
PYTEST_WORKERS ?= auto
test: $(STAMP)
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) --durations=15

test-fast: $(STAMP)
	$(PY) -m pytest -q -n $(PYTEST_WORKERS) -m "not slow"

# ruff (pyflakes, pycodestyle errors, bugbear; and the formatter, which must leave every file as it is)
# over the code, the tests and the benches; mypy --strict on the packages pyproject.toml lists
# (CONTRIBUTING.md); `make format` applies the formatter
lint: $(STAMP)
	$(VENV)/bin/ruff check src tests bench
	$(VENV)/bin/ruff format --check src tests bench
	$(VENV)/bin/mypy

format: $(STAMP)
	$(VENV)/bin/ruff format src tests bench

bench: $(STAMP)
	for f in bench/bench_*.py; do $(PY) $$f || exit 1; done

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info
