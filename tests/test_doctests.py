"""The docstring examples are tests: every module of pkg/twoport with a ``>>>`` example runs here.

The modules are found by reading the sources, so a new example is picked
up without a list to maintain; ``make test`` runs this file.
"""

import doctest
import importlib
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "pkg" / "twoport"


def _modules():
    out = []
    for p in sorted(PKG.rglob("*.py")):
        if ">>>" not in p.read_text(encoding="utf-8"):
            continue
        parts = list(p.relative_to(PKG.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.append(".".join(parts))
    return out


MODULES = _modules()


def test_examples_exist_where_promised():
    for name in (
        "twoport.design",
        "twoport.impedance",
        "twoport.llewellyn",
        "twoport.general.design",
        "twoport.general.device",
    ):
        assert name in MODULES, name


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted > 0, f"{name}: no example ran"
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed"
