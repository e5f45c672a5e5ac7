# Two commands set everything up on a fresh machine: `make demo` and `make test`.
PY      ?= python3.11
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
export ROS_LOG_DIR ?= $(CURDIR)/.ros_log
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: demo test test-fast test-reliability bench lint format clean viewer-check

$(BIN)/python:
	@command -v $(PY) >/dev/null 2>&1 || { echo "error: $(PY) not found; install Python 3.11 or run 'make PY=/path/to/python3.11'"; exit 2; }
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e ".[test]"
	@touch $(STAMP)

demo: $(STAMP)
	$(BIN)/fishtail-twin demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

# The edit loop: no ROS processes, nothing marked slow, not the reliability campaign (its
# own target below); about 20 s of CPU.
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow and not ros and not reliability"

# The fault-injection and bad-input campaign alone (it is part of `make test` too).
test-reliability: $(STAMP)
	$(BIN)/python -m pytest -q -m reliability

bench: $(STAMP)
	$(BIN)/python -m pip install -q -r benchmarks/requirements.txt
	$(BIN)/fishtail-twin bench all -o BENCHMARKS.md

# The live twin in Lichtblick's web app (tools/viewer_check.py): LICHTBLICK_WEB=DIR/web;
# skipped with a note when unset. Needs Chromium (Debian's) and Playwright (installed here).
viewer-check: $(STAMP)
	@if [ -n "$$LICHTBLICK_WEB" ]; then \
	  $(BIN)/python -c "import playwright" 2>/dev/null || $(BIN)/python -m pip install -q -e ".[viewer]"; \
	  command -v chromium >/dev/null 2>&1 || { [ "$$(id -u)" = 0 ] && apt-get install -y -q chromium >/dev/null; } || true; \
	fi
	$(BIN)/python tools/viewer_check.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) .ros_log build *.egg-info
