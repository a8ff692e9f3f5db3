# Set-up and the two jobs. Each target creates the virtual environment on first use.
# torch comes first, pinned to the local CPU wheel: an unpinned torch would pull a multi-GB CUDA build.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: install test main slow

# motrix-deploy (automl export --format motrix-deploy) comes with --no-deps: it pins pydantic,
# onnxruntime and gymnasium older than ours and runs on ours (see pyproject's export extra).
$(BIN)/automl: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q torch==2.13.0
	$(BIN)/pip install -q -e ".[test]"
	$(BIN)/pip install -q --no-deps motrix-deploy==0.4.0 motrix-env-core==0.4.0
	touch $(BIN)/automl

install: $(BIN)/automl

test: install
	@command -v chromium >/dev/null || echo "note: install Debian chromium for the report test (apt-get install chromium chromium-driver)"
	# two workers (pytest-xdist) for the rest; the tests that time things or use the cluster run alone after
	MUJOCO_GL=egl $(BIN)/pytest -q -n 2 -m "not slow and not serial and not cluster"
	MUJOCO_GL=egl $(BIN)/pytest -q -m "not slow and (serial or cluster)"

slow: install
	MUJOCO_GL=egl $(BIN)/pytest -q -m slow

main: install  ## a small real campaign (plan quick, half an hour) on the default SQLite database
	MUJOCO_GL=egl $(BIN)/automl --mode full --plan quick --budget-hours 0.5
