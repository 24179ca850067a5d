# parsph — developer entry points (GNU make).
#
#   make demo    set up if needed, run the heat-conduction validation cube on 2 ranks
#   make test    set up if needed, run the serial and the two-rank test suites
#   make setup   Debian packages + .venv + editable install (quick when done)
#   make clean / make distclean
#
# Overridable from the command line, e.g.  make test MPIRUN=srun
#                                          make test PYTEST_ARGS='-k heat -x'
#                                          make test TEST_WORKERS=0

SHELL := /bin/bash

VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.parsph-stamp

IS_ROOT := $(filter 0,$(shell id -u))
SUDO    := $(if $(IS_ROOT),,sudo)

# Open MPI refuses to run as root without --allow-run-as-root; --oversubscribe
# lets 2 ranks (or more) run on small VMs whatever the slot count.
MPIRUN  ?= mpirun $(if $(IS_ROOT),--allow-run-as-root) --oversubscribe

# Debian's hypre links OpenMP: one thread per rank, or ranks fight for cores.
RUN_ENV := OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

PYTEST_ARGS ?=

# The serial suite (one rank per test) runs this many tests at a time
# (pytest-xdist); 0 runs them one after another in one process.
TEST_WORKERS ?= 2

DEB_PACKAGES := openmpi-bin libopenmpi-dev petsc-dev python3-petsc4py \
                python3-mpi4py python3-numba python3-h5py python3-venv \
                python3-scipy python3-matplotlib

DEMO_CASE := cases/validation/heat_cube.py
DEMO_OUT  := results/heat_cube

.DEFAULT_GOAL := help
.PHONY: help setup system-packages verify demo test clean distclean

help:
	@echo "make demo       set up if needed, run $(DEMO_CASE) on 2 ranks into $(DEMO_OUT)/"
	@echo "make test       set up if needed, run the serial and the two-rank test suites"
	@echo "make setup      Debian packages, $(VENV) (--system-site-packages), editable install"
	@echo "make clean      remove results/ and build leftovers (keeps $(VENV))"
	@echo "make distclean  clean, and remove $(VENV)"
	@echo "MPIRUN = $(MPIRUN)"

# ---------------------------------------------------------------- setup ----

setup: system-packages $(STAMP) verify

# Step 1: Debian packages. One dpkg call; count packages that are really
# installed (a removed-but-not-purged package still answers `dpkg -s`).
system-packages:
	@n=$$(dpkg -s $(DEB_PACKAGES) 2>/dev/null | grep -c '^Status: install ok installed'); \
	if [ "$$n" -ne $(words $(DEB_PACKAGES)) ]; then \
	  echo "setup: installing Debian packages: $(DEB_PACKAGES)"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y $(DEB_PACKAGES); \
	fi

# Step 2: the virtual environment, on top of Debian's Python and its packages
# (petsc4py, mpi4py, numba, h5py come from Debian).
$(PY): | system-packages
	/usr/bin/python3 -m venv --system-site-packages $(VENV)

# Step 3: editable install, redone only when pyproject.toml changes.
# 'numpy<2' keeps Debian's numpy (the ABI of Debian's petsc4py and numba).
# setuptools' editable finder records whether parsph/ is a regular package
# when it is installed, so the stamp is only written once parsph/__init__.py
# exists (until then every `make setup` reinstalls). Modules and subpackages
# added later need no reinstall.
$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -e '.[test]' 'numpy<2'
	@if [ -f parsph/__init__.py ]; then touch $@; else \
	  echo "setup: parsph/__init__.py not there yet; will reinstall next time"; fi

verify: | $(STAMP)
	@$(PY) -c "import numpy, numba, mpi4py, h5py, petsc4py, scipy, meshio" || \
	  { echo "setup: FAILED: $(PY) cannot import the packages above (see the error)." \
	         "Try 'make distclean setup'." >&2; exit 1; }
	@$(PY) -c "import sys, numpy; v = int(numpy.__version__.split('.')[0]); sys.exit(v >= 2)" || \
	  { echo "setup: FAILED: numpy >= 2 in $(VENV); Debian's petsc4py/numba need numpy<2." \
	         "Run: $(PY) -m pip install 'numpy<2'" >&2; exit 1; }

# ----------------------------------------------------------------- demo ----

demo: setup
	env $(RUN_ENV) $(MPIRUN) -n 2 $(PY) -m parsph $(DEMO_CASE) --out $(DEMO_OUT)
	@echo
	@echo "Results are in $(DEMO_OUT)/:"
	@echo "  summary.json      case, ranks, particles, steps, timings, metrics, errors"
	@echo "  run.log           the run's log"
	@echo "  particles.xdmf    open in ParaView as a time series (data in particles_*.h5)"
	@echo "  checkpoints/      step_NNNNNNNN.h5 and latest.h5 (restart with --restart)"

# ----------------------------------------------------------------- test ----

# Both suites always run; the target fails if either failed.
# The two-rank run skips pytest's cache plugin so the ranks don't both write it.
test: setup
	@serial=0; mpi=0; \
	echo "== serial suite: pytest -n $(TEST_WORKERS) tests"; \
	env $(RUN_ENV) $(PY) -m pytest -q --timeout=600 -n $(TEST_WORKERS) --dist worksteal \
	    $(PYTEST_ARGS) tests || serial=$$?; \
	echo "== two-rank suite: $(MPIRUN) -n 2 pytest --with-mpi tests/mpi"; \
	env $(RUN_ENV) $(MPIRUN) -n 2 $(PY) -m pytest -q --with-mpi --timeout=300 \
	    -p no:cacheprovider $(PYTEST_ARGS) tests/mpi || mpi=$$?; \
	echo "== serial suite exit $$serial, two-rank suite exit $$mpi"; \
	[ $$serial -eq 0 ] && [ $$mpi -eq 0 ]

# ---------------------------------------------------------------- clean ----

clean:
	rm -rf results build dist .pytest_cache .numba_cache *.egg-info
	find . -path ./$(VENV) -prune -o -path ./.git -prune -o \
	     -type d -name __pycache__ -print0 | xargs -0r rm -rf

distclean: clean
	rm -rf $(VENV)
