# Everything a fresh machine with Python 3.11 and make needs: `make lab`, `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV ?= .venv
BIN := $(VENV)/bin
CHAPTERS ?= $(notdir $(wildcard solutions/[0-9][0-9]_*))
SUBMISSIONS ?= submitted
RESULTS ?= results
JOBS ?= 2
PYTEST_ARGS ?= -n 2 --dist loadgroup

.PHONY: help venv lab test lint release grade formgrader clean-outputs sandbox-tools browser-tools book bench clean

help:
	@echo "make lab       create .venv and open JupyterLab on the student notebooks"
	@echo "make test      create .venv and run the whole test suite"
	@echo "make lint      ruff on all the Python code (rules in pyproject.toml)"
	@echo "make release   regenerate notebooks/ from solutions/ (CHAPTERS=01_frames for one)"
	@echo "make grade     grade SUBMISSIONS=submitted (folder or LMS zip) into RESULTS=results, JOBS=2, ROSTER=csv"
	@echo "make formgrader  JupyterLab on the course root: manual grading at /formgrader"
	@echo "make book      build the course as a static HTML book in build/book/html (BOOK_REPO_URL=...)"
	@echo "make bench     time the autograder and the Zhang calibration (benchmarks/)"

$(BIN)/.installed: environment.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

venv: $(BIN)/.installed

# Jupyter refuses to run as root without --allow-root (containers, cloud shells).
LAB_ARGS ?= $(if $(filter 0,$(shell id -u)),--allow-root,)

lab: venv
	$(BIN)/jupyter lab --ServerApp.root_dir=notebooks $(LAB_ARGS)

# The autograder's sandbox is bubblewrap (Debian package); install it when we may.
sandbox-tools:
	@command -v bwrap >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    apt-get update -qq && apt-get install -y -qq bubblewrap >/dev/null; \
	  else echo "bubblewrap is missing: the sandboxed grading tests will be skipped"; fi; }

# The browser tests drive Debian's chromium (Playwright's own browser download is not used).
browser-tools:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    apt-get update -qq && apt-get install -y -qq chromium >/dev/null; \
	  else echo "chromium is missing: the browser tests will be skipped (apt-get install chromium)"; fi; }

# ruff on all the Python code: grader, benchmarks, tests, the helper package, the book's build (rules in pyproject.toml)
lint: venv
	$(BIN)/ruff check autograder benchmarks tests camgeo book

test: venv sandbox-tools browser-tools
	MPLBACKEND=Agg $(BIN)/python -m pytest $(PYTEST_ARGS)

release: venv
	@for ch in $(CHAPTERS); do \
	  $(BIN)/nbgrader generate_assignment $$ch --force --no-db --log-level=WARN || exit 1; \
	done

clean-outputs: venv
	$(BIN)/jupyter nbconvert --clear-output --inplace solutions/*/*.ipynb

# The executed solution notebooks as a static site; unchanged chapters come from build/book/cache.
# BOOK_REPO_URL (and BOOK_REPO_BRANCH) set where the pages link to; default: git's origin.
book: venv
	$(BIN)/python book/build.py --out build/book --jobs $(JOBS)

# Exit status 1 when a submission was refused or nothing was graded (GRADE_ARGS=--allow-refused relaxes it)
ROSTER ?=
GRADE_ARGS ?=
grade: venv sandbox-tools
	@test -e "$(SUBMISSIONS)" || { echo "make grade: no $(SUBMISSIONS)/ here; put SUBMISSIONS/<student_id>/<chapter>/<chapter>.ipynb there or pass SUBMISSIONS=path (a folder or an LMS zip)"; exit 2; }
	$(BIN)/python -m autograder grade $(SUBMISSIONS) --out $(RESULTS) --jobs $(JOBS) $(if $(ROSTER),--roster $(ROSTER),) $(GRADE_ARGS)

# The formgrader is a Jupyter server extension of nbgrader: a server started in the course root
# (this folder, where nbgrader_config.py is) serves it at /formgrader.
formgrader: venv
	$(BIN)/jupyter lab --ServerApp.root_dir=. $(LAB_ARGS)

bench: venv sandbox-tools
	$(BIN)/python benchmarks/bench_grading.py
	$(BIN)/python benchmarks/bench_zhang.py

clean:
	rm -rf $(VENV) data/cache .pytest_cache
