# twoport-haptics: the two commands a newcomer needs are `make book` and `make test`.
# Both create .venv from requirements.txt when it is missing or older than requirements.txt.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: book test figures benchmarks clean venv

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	touch $(STAMP)

figures: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m twoport figures --out figures

book: $(STAMP) figures
	rm -rf _build
	$(BIN)/jupyter-book build . -W -n --keep-going

test: $(STAMP)
	MPLBACKEND=Agg $(BIN)/python -m pytest

benchmarks: $(STAMP)
	$(BIN)/python benchmarks/bench_llewellyn.py
	$(BIN)/python benchmarks/bench_design.py

clean:
	rm -rf _build
