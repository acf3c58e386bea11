# Top-level targets. Each sets itself up on a fresh machine: a local virtual environment in
# .venv with pydsph installed (editable) into it, created when missing or when pyproject.toml changes.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python

# Byte-code for every Python process the targets start, kept with the environment (nothing in
# the checkout): a test run starts a few hundred tool processes, and each would otherwise compile
# numpy, numba, vtk and ours from source again where PYTHONDONTWRITEBYTECODE is set (137 s
# against 191 s for a warm suite on 2 cores).
export PYTHONDONTWRITEBYTECODE :=
export PYTHONPYCACHEPREFIX := $(CURDIR)/$(VENV)/pycache

.PHONY: test test-slow example bench clean

# Reinstall when a package appears: the editable install maps the packages it saw.
# --no-compile: Python byte-compiles only what is imported (all of vtk, matplotlib, pandas: ~20 s).
$(VENV)/.installed: pyproject.toml $(wildcard */__init__.py)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q --no-compile -e '.[test]'
	touch $@

# One pytest worker per core (pytest-xdist), a test file per worker at a time: most of a cold run
# is numba compiling, which is single-threaded, so the second core compiles other kernels.
test: $(VENV)/.installed
	$(VENV)/bin/ruff check .
	$(PY) -m pytest -q -n auto --dist loadfile -m "not slow"

# The long validation runs (the slow marker): DualSPHysics agreement at every PART, finer
# resolutions, the 3-D strip, the stress suite.
test-slow: $(VENV)/.installed
	$(PY) -m pytest -q -m slow

example: $(VENV)/.installed
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(MAKE) -C examples main

bench: $(VENV)/.installed
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(PY) benchmarks/run_all.py
	$(PY) benchmarks/bench_mdbc.py
	$(PY) benchmarks/scaling.py

clean:
	rm -rf $(VENV) build *.egg-info
