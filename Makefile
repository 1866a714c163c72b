# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
# `make test` runs the suite without the tests marked `slow`; `make test-slow` runs only those,
# `make test-all` both (what CI runs, .ci/run).
# `make lab` opens the notebooks in JupyterLab; `make notebooks` re-executes them and stores
# their outputs (the 3-D views as pictures, which needs Debian's chromium).
# `make docs` builds the documentation site (docs/, Sphinx) into docs/_build/html, offline,
# with every warning an error.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NB_STAMP := $(VENV)/.notebooks
DOCS_STAMP := $(VENV)/.docs
LINT_STAMP := $(VENV)/.lint

.PHONY: demo test test-slow test-all bench clean lab notebooks docs lint

# The editable install puts the repository root on sys.path (setuptools' compat mode), so the
# package is found ahead of a same-named folder in the working directory (a clone named
# `fivehand` seen from its parent would otherwise import as an empty namespace package).
EDITABLE := --config-settings editable_mode=compat
# JupyterLab refuses to start as root (containers) without --allow-root.
LAB_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install $(EDITABLE) -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/fivehand info --hl 0.19 --hb 0.09
	$(VENV)/bin/fivehand urdf --hl 0.19 --hb 0.09 -o out/fivehand_right.urdf
	rm -rf out/synthesis
	$(VENV)/bin/fivehand synthesize examples/jobs/primitives.yaml --out out/synthesis --quiet
	$(VENV)/bin/fivehand report --out report --synthesis out/synthesis --screenshot report/report.png

test: $(STAMP)
	$(PY) -m pytest -m "not slow"

test-slow: $(STAMP)
	$(PY) -m pytest -m slow

test-all: $(STAMP)
	$(PY) -m pytest

$(NB_STAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install $(EDITABLE) -e ".[test,notebooks]"
	touch $(NB_STAMP)

lab: $(NB_STAMP)
	$(VENV)/bin/jupyter lab notebooks $(LAB_ROOT)

notebooks: $(NB_STAMP)
	$(PY) notebooks/execute.py

$(DOCS_STAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install $(EDITABLE) -e ".[test,docs]"
	touch $(DOCS_STAMP)

# The API reference is generated from the package as it is: pages generated for modules
# that have since moved are removed first.
docs: $(DOCS_STAMP)
	rm -rf docs/_autosummary
	$(PY) -m sphinx -W --keep-going -b html docs docs/_build/html

$(LINT_STAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install $(EDITABLE) -e ".[test,lint]"
	touch $(LINT_STAMP)

# Style (ruff check, ruff format --check) and static types (mypy) of the package.
lint: $(LINT_STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

clean:
	rm -rf $(VENV) out report build dist *.egg-info docs/_build docs/_autosummary
