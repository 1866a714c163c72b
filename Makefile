# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
# `make lab` opens the notebooks in JupyterLab; `make notebooks` re-executes them and stores
# their outputs (the 3-D views as pictures, which needs Debian's chromium).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NB_STAMP := $(VENV)/.notebooks

.PHONY: demo test bench clean lab notebooks

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install -e ".[test]"
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(VENV)/bin/fivehand info --hl 0.19 --hb 0.09
	$(VENV)/bin/fivehand urdf --hl 0.19 --hb 0.09 -o out/fivehand_right.urdf
	@echo "wrote out/fivehand_right.urdf"
	rm -rf out/synthesis
	$(VENV)/bin/fivehand synthesize examples/jobs/primitives.yaml --out out/synthesis --quiet
	$(VENV)/bin/fivehand report --out report --synthesis out/synthesis --screenshot report/report.png

test: $(STAMP)
	$(PY) -m pytest

$(NB_STAMP): $(STAMP) pyproject.toml
	$(PY) -m pip install -e ".[test,notebooks]"
	touch $(NB_STAMP)

lab: $(NB_STAMP)
	$(VENV)/bin/jupyter lab notebooks

notebooks: $(NB_STAMP)
	$(PY) notebooks/execute.py

clean:
	rm -rf $(VENV) out report build dist *.egg-info
