# The two commands of the README: `make demo` (set up, then the main job) and `make test`
# (set up, then the test suite). Both create .venv on first use. `make docs` builds the
# documentation site into site/ (strict: a broken link or anchor fails it).
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
# torch is pinned to the CPU build that the machine provides; an unpinned torch pulls CUDA.
TORCH ?= torch==2.13.0

.PHONY: setup demo test test-slow lint bench docs clean

$(BIN)/dronesearch: setup.cfg pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet "$(TORCH)"
	$(BIN)/pip install --quiet -e ".[dev,ray,rllib,video,interop,docs]"
	@touch $@

setup: $(BIN)/dronesearch

demo: setup
	$(BIN)/dronesearch demo

test: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/pytest -n 2 -q

test-slow: setup
	$(BIN)/pytest -q -m slow

lint: setup
	$(BIN)/ruff check .
	$(BIN)/mypy

bench: setup
	$(BIN)/dronesearch bench

# The site, strictly: any warning of mkdocs or mkdocstrings fails. Its hook
# (scripts/docs_hooks.py) first rewrites the generated pages docs/reference/config.md and
# cli.md, which are committed too (tests/test_docs_reference.py checks they are current).
docs: setup
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir site

clean:
	rm -rf $(VENV) *.egg-info .pytest_cache .mypy_cache .ruff_cache site
