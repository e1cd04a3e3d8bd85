"""The equation index (book/equation_index.md) names only things that exist."""

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
INDEX = (ROOT / "book" / "equation_index.md").read_text(encoding="utf-8")
ERRATA = (ROOT / "book" / "errata.md").read_text(encoding="utf-8")


def _tests_named(text):
    found = re.findall(r"`(?:tests/)?(test_\w+\.py)::(\w+)`", text)
    return sorted({("tests/" + path, name) for path, name in found})


def _library_names(text):
    return sorted(set(re.findall(r"`((?:tp|twoport\.(?:figures|toy|sampled))\.\w+)`", text)))


def _defined_tests(path):
    tree = ast.parse((ROOT / path).read_text(encoding="utf-8"))
    return {
        n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
    }


@pytest.mark.parametrize("path,name", _tests_named(INDEX) + _tests_named(ERRATA))
def test_cited_test_exists(path, name):
    assert (ROOT / path).exists(), path
    assert name in _defined_tests(path), f"{path}::{name} is cited but not defined"


@pytest.mark.parametrize("dotted", _library_names(INDEX) + _library_names(ERRATA))
def test_cited_library_name_exists(dotted):
    head, name = dotted.rsplit(".", 1)
    module = importlib.import_module("twoport" if head == "tp" else head)
    assert callable(getattr(module, name, None)) or hasattr(module, name), dotted


def test_every_equation_and_figure_has_a_row():
    for n in range(1, 22):
        assert f"<eq-{n}>`" in INDEX, f"equation ({n}) has no row"
    for n in range(1, 7):
        assert f"<fig-paper-{n}>`" in INDEX, f"figure {n} has no row"
