# twoport-haptics: the two commands a newcomer needs are `make book` and `make test`.
# Both create .venv from requirements.txt when it is missing or older than
# requirements.txt / pyproject.toml.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# Python caches byte-compiled modules (and pytest its rewritten test modules) in __pycache__
# folders (ignored by git), whatever the caller's PYTHONDONTWRITEBYTECODE says: without the cache
# every pytest worker, notebook kernel and CLI subprocess compiles the tests and the library again
# (about 3 s of CPU per pytest process).
unexport PYTHONDONTWRITEBYTECODE
# figures/ is regenerated only when the library (or the toy's recording) changes: rewriting them would
# make Sphinx re-read every page that shows one (a no-change rebuild must be fast).
FIGSTAMP := _build/.figures-made
LIBRARY  := $(shell find pkg/twoport -name '*.py' -o -name '*.json')
# The stored atlas of the true sampled-data loop (twoport.atlas), drawn by `make figures`.
ATLAS    := figures/atlas_impedance.npz

.PHONY: book book-clean check-book screenshots test figures atlas benchmarks benchmarks-book benchmarks-speed hypothesis mutants clean venv

venv: $(STAMP)

# From scratch whenever requirements.txt or pyproject.toml change: pip install only
# adds, so a removed pin would stay installed; a new venv equals requirements.txt.
# Stops first, with one line, on a Python older than requires-python (3.11).
$(STAMP): requirements.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null || { \
	  echo "error: $(PYTHON) is Python $$($(PYTHON) -c 'import platform; print(platform.python_version())' 2>/dev/null || echo '(not found)'); twoport-haptics needs Python >= 3.11 (set PYTHON=python3.11)" >&2; exit 1; }
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	touch $(STAMP)

# Regenerate every figure of the library into figures/ (always).
figures: $(STAMP)
	rm -f $(FIGSTAMP)
	$(MAKE) $(FIGSTAMP)

$(FIGSTAMP): $(STAMP) $(LIBRARY) $(wildcard $(ATLAS))
	MPLBACKEND=Agg $(BIN)/python -m twoport figures --out figures
	mkdir -p _build && touch $(FIGSTAMP)

# Recompute the stored atlas (984 worst-case searches of twoport.sampled, about 1-2 min on a
# LocalCluster of 2 cores), then redraw its figure.  Not part of `make book` or `make test`;
# rerun after a change of the sampled-data loop's results (tests/test_atlas.py recomputes a few
# cells and fails when they differ).  An interrupted run resumes from $(ATLAS).parts/.
atlas: $(STAMP)
	rm -f $(ATLAS)
	$(BIN)/python -m twoport atlas impedance --m 0.1 --b 1 --T 0.001 --k-c 0:20000:41 --b-c 0.5:12:24 --chunk 24 --out $(ATLAS)
	$(MAKE) figures

# Build the book (HTML in _build/html), warnings as errors.  Incremental: Sphinx
# re-reads only changed pages and jupyter-cache re-executes only changed notebooks;
# `make book-clean` (what CI does, on a fresh clone) builds from nothing.
# figures/ first, when the library changed ($(FIGSTAMP)).  .ci/run builds with BOOK_FIGURES= (the
# committed figures as they are): its make test renders every figure once, over a copy of
# figures/, and fails when a file's bytes differ from the committed ones.
BOOK_FIGURES := $(FIGSTAMP)
book: $(STAMP) $(BOOK_FIGURES)
	$(BIN)/jupyter-book build . -W -n --keep-going

book-clean: $(STAMP)
	rm -rf _build
	$(MAKE) book

# Every test marked built_book: the built book in headless Chromium, offline
# (tests/test_browser.py, tests/test_browser_toy.py, tests/test_browser_toy_widget.py), the checks
# of the built HTML (tests/test_built_book.py) and of the API page (tests/test_api_page.py).  Needs
# /usr/bin/chromium (Debian's chromium package: .ci/run installs it).  Only these files are
# collected (tests/test_book_sources.py checks that no other file has a built_book test).
BUILT_BOOK_TESTS := tests/test_browser.py tests/test_browser_toy.py tests/test_browser_toy_widget.py \
                    tests/test_built_book.py tests/test_api_page.py
check-book: book
	TWOPORT_REQUIRE_BOOK=1 $(BIN)/python -m pytest -p no:xdist -m built_book $(BUILT_BOOK_TESTS)

# check-book, and a JPEG of every page at 1280 and 390 px in _build/screenshots/ (for a person to
# look at: CI does not take them, they cost about as much as the rest of the walk).
screenshots: book
	TWOPORT_SCREENSHOTS=1 TWOPORT_REQUIRE_BOOK=1 $(BIN)/python -m pytest -p no:xdist -m built_book $(BUILT_BOOK_TESTS)

# The linter (ruff) and the type checker (mypy on pkg/twoport, both configured in pyproject.toml),
# then everything but the built-book checks:
# library, CLI, figures, notebooks (nbval),
# on every core (pytest-xdist; each file stays on one worker, so a notebook keeps its kernel).
# The notebooks: nbval (--nbval-lax, tests/sanitize.cfg) compares each one's checked outputs
# with the committed ones, executing it in a fresh kernel.  With
# TWOPORT_NBVAL_REPLAY=_build/.jupyter_cache (.ci/run, right after building the book from
# nothing) it executes none: the plugin tests/_nbval_replay.py hands nbval the executions the
# book build stored there (a notebook without one, or with one older than the library, fails),
# so CI executes each notebook once.
test: $(STAMP)
	$(BIN)/ruff check pkg tests benchmarks book/_ext
	$(BIN)/python -m mypy
	MPLBACKEND=Agg $(BIN)/python -m pytest -p tests._nbval_replay -m "not built_book" -n auto --dist loadfile

benchmarks: $(STAMP)
	$(BIN)/python benchmarks/bench_speed.py --fast
	$(BIN)/python benchmarks/bench_llewellyn.py
	$(BIN)/python benchmarks/bench_design.py
	$(BIN)/python benchmarks/bench_toy.py
	$(BIN)/python benchmarks/bench_atlas.py

# Issue 25's big property run: every hypothesis property of tests/test_properties.py and
# tests/test_properties_general.py (the public API, twoport.general included) with the big budget
# of tests/_hypothesis_profiles.py, 6,000 examples each, 120,000 in all (hours on one core;
# `make test` keeps 250 each).  TWOPORT_HYPOTHESIS_EXAMPLES=N sets another count per property.
hypothesis: $(STAMP)
	TWOPORT_HYPOTHESIS=big MPLBACKEND=Agg $(BIN)/python -m pytest -p no:cacheprovider -n auto \
	  --hypothesis-show-statistics tests/test_properties.py tests/test_properties_general.py

# Issue 25's mutation run: each hand-made mutant of benchmarks/mutants.py applied to a temporary
# copy of pkg/ (never to the tracked files), its listed tests run against the copy; prints the
# killed/survived table (minutes; benchmarks/README.md has the last one).
mutants: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python benchmarks/mutants.py

# Issues 13 and 28's table, every row in one run: the rows above plus make book-clean, make test
# and .ci/run on a fresh clone, each against commit PEER (make benchmarks-speed PEER=REV), five
# times interleaved (about two hours; removes and rebuilds _build).
PEER ?= main
benchmarks-speed: $(STAMP)
	$(BIN)/python benchmarks/bench_speed.py --peer $(PEER) --venv $(abspath $(BIN)/..)

# Times make book-clean, a no-change make book, the browser checks and make test
# (several minutes; removes and rebuilds _build).
benchmarks-book: $(STAMP)
	$(BIN)/python benchmarks/bench_book.py

clean:
	rm -rf _build
