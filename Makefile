# Two commands on a fresh machine (see README):
#   make reproduce   set up, then regenerate every result of the study
#   make test        set up, then run the whole test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)

# Debian packages the pipeline runs: LIGGGHTS (without its recommended
# ParaView stack), pdftotext, LaTeX for the paper, graphviz for the rule graph,
# and the tools that build LIGGGHTS from Debian's source (src/liggghts/build.sh).
DEBIAN_PACKAGES := liggghts poppler-utils latexmk texlive-latex-base \
	texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended graphviz \
	cmake ninja-build g++ patch xz-utils curl

# Caches stay inside the checkout.
export PIP_CACHE_DIR := $(CURDIR)/.cache/pip
export MPLCONFIGDIR := $(CURDIR)/.cache/matplotlib
export XDG_CACHE_HOME := $(CURDIR)/.cache/xdg
export JUPYTER_CONFIG_DIR := $(CURDIR)/.cache/jupyter/config
export JUPYTER_DATA_DIR := $(CURDIR)/.cache/jupyter/data
export IPYTHONDIR := $(CURDIR)/.cache/ipython
export OMPI_MCA_ess_singleton_isolated := 1

.PHONY: setup debian liggghts-library reproduce test test-fast test-slurm lock lint mutation package-alpha rulegraph report clean
.DEFAULT_GOAL := reproduce

setup: debian $(VENV)/.installed liggghts-library

debian:
	@missing=""; for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if ! $(PYTHON) -c "import ensurepip, venv" 2>/dev/null; then missing="$$missing python3-venv"; fi; \
	if [ -n "$$missing" ]; then \
	  echo "make setup: installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -q && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $$missing; \
	fi

# LIGGGHTS built from Debian's source package with the project's bond style
# (src/liggghts): once, then reused from the cache (.cache/liggghts, or
# FIBERDT_LIGGGHTS_CACHE=dir to share one between clones).
liggghts-library: debian
	src/liggghts/build.sh

$(VENV)/.installed: requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --require-hashes -r requirements.lock
	$(BIN)/python -m pip install -q --no-deps --no-build-isolation -e .
	# matplotlib's font cache (in MPLCONFIGDIR, inside the checkout) built once here: the first
	# make test-fast of a fresh clone built it in every worker (66.8 s against 54.0 s warm)
	$(BIN)/python -c "import matplotlib.font_manager"
	touch $@

# The LIGGGHTS runs of bond_style fiber (liggghts.bond fork or guo) need the
# library built from source; it runs the composite bond as Debian's does.
LIGGGHTS_LIBRARY = FIBERDT_LIGGGHTS_LIBRARY="$${FIBERDT_LIGGGHTS_LIBRARY:-$$(src/liggghts/build.sh --print-library)}"

reproduce: setup
	$(LIGGGHTS_LIBRARY) $(BIN)/snakemake -j$(JOBS)

test: setup
	$(LIGGGHTS_LIBRARY) FIBERDT_REQUIRE_LIGGGHTS=1 $(BIN)/python -m pytest

# The unit tests alone, in under a minute on two cores: no workflow run or
# parse, no LIGGGHTS run, no long solver sweep or deliberate wait (markers
# slow and workflow), the property tests on fewer examples (hypothesis
# profile fast), one worker per core (pytest-xdist; an idle worker takes
# tests queued for the other, worksteal), each with one BLAS
# thread (two workers of two threads each on two cores took 15 % longer).
test-fast: setup
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 $(BIN)/python -m pytest -m "not slow and not workflow" --hypothesis-profile fast -q -n auto --dist worksteal

# The smoke study through SLURM on a private single-node cluster (installs
# slurmctld, slurmd, munge), compared with a local run, every SLURM job's
# request checked; minutes. SLURM_TEST_ARGS=--compare-arrays also runs the
# SLURM profile without job arrays.
test-slurm: setup
	$(LIGGGHTS_LIBRARY) .ci/slurm-test $(SLURM_TEST_ARGS)

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check src tests benchmarks workflow/scripts
	$(BIN)/snakemake --lint
	$(BIN)/snakefmt --check Snakefile workflow

# Mutation check of the physics modules (mutmut; minutes; not part of `make test`).
# Prints the score and the surviving mutants (`mutmut show NAME` shows one).
# Survivors are the result, not a failure; mutmut failing to run (its clean
# test run or its stats failed) is, and shows the end of its log.
mutation: setup
	rm -rf mutants
	mkdir -p .cache
	$(BIN)/mutmut run > .cache/mutmut.log 2>&1 || { tail -n 40 .cache/mutmut.log; exit 1; }
	$(BIN)/python benchmarks/mutation_score.py

# Ship the default study's fitted alpha with the package (for `fiberdt timestep`),
# and what it was fitted on (the study's material and ranges).
package-alpha: setup
	$(BIN)/snakemake -j$(JOBS) results/tables/fitted_alpha.csv
	cp results/tables/fitted_alpha.csv src/fiberdt/data/fitted_alpha.csv
	$(BIN)/python -m fiberdt.study.fitted_scope config/config.yaml src/fiberdt/data/fitted_alpha.json

# The README's picture of the rules; a failing step stops here, the old picture intact.
rulegraph: setup
	mkdir -p .cache
	$(BIN)/snakemake --rulegraph > .cache/rulegraph.dot
	sed -n '/^digraph/,$$p' .cache/rulegraph.dot > .cache/rulegraph.graph
	test -s .cache/rulegraph.graph || { echo "make rulegraph: snakemake printed no graph" >&2; exit 1; }
	dot -Tsvg .cache/rulegraph.graph > .cache/rulegraph.svg
	mv .cache/rulegraph.svg docs/rulegraph.svg

# The Snakemake report of the results (run after `make reproduce`).
report: setup
	$(BIN)/snakemake --report results/report.html

# Regenerate requirements.lock from pyproject.toml (needs network and uv).
lock:
	uv pip compile pyproject.toml --extra pipeline --extra plot --extra workflow --extra test --extra build --extra dev \
	  --python-version 3.11 --generate-hashes -o requirements.lock

clean:
	rm -rf results .snakemake mutants
