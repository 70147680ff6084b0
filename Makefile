# Two commands for a fresh machine: `make demo` (main job on the examples) and `make test`.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
OUT ?= out

.PHONY: demo test lint bench clean clean-cache

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[test]"
	touch $@

demo: $(VENV)/.installed
	$(VENV)/bin/springleg reproduce --out $(OUT)/reproduce
	$(VENV)/bin/springleg simulate examples/edubot.toml --out $(OUT)/edubot-literal
	$(VENV)/bin/springleg simulate examples/edubot-tripod.toml --out $(OUT)/edubot-tripod
	@echo "outputs in $(OUT)/: reproduce/report.md (the study redone), edubot-literal (its gait as given), edubot-tripod (a gait that runs)"

test: $(VENV)/.installed lint
	$(PY) -m pytest -q

lint: $(VENV)/.installed
	$(VENV)/bin/ruff check src tests benchmarks
	$(VENV)/bin/lint-imports

bench: $(VENV)/.installed
	$(PY) benchmarks/run.py

clean:
	rm -rf $(VENV) $(OUT)

# numba caches compiled kernels by the file that holds each kernel; after editing a kernel
# module, clear the cache so that callers in other files recompile
clean-cache:
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
