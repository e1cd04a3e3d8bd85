"""The library's layering, written down once: ORDER below.

Each module imports only from modules before it in ORDER (so there is no
import circle and no import from a lower layer to a higher one), every
module of the package and of its subpackages is placed in ORDER, and the
core never imports matplotlib, pymunk, pygame or python-control at import
time.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "pkg" / "twoport"

#: Import order, lowest layer first, as dotted names below ``twoport`` (a subpackage's
#: ``__init__`` is the subpackage's name and comes after its modules):
#: two-port algebra and Llewellyn -> discretisation -> device, displays, couplings ->
#: design, Z-width -> the sampled-data loop -> atlas -> figures, toy, CLI.
ORDER = [
    "_optional",
    "_validate",
    "immittance",
    "llewellyn",
    "discrete",
    "device",
    "impedance",
    "admittance",
    "duality",
    "defaults",
    "design",
    "zwidth",
    "passivity",
    # general devices (issue 18): device models, delay and encoder, design
    "general.device",
    "general.sensing",
    "general.design",
    # the true sampled-data loop
    "sampled.terminations",
    "sampled.interfaces",
    "sampled.plant",
    "sampled.controllers",
    "sampled.loop",
    "sampled.timeseries",
    "sampled.search",
    "sampled",
    # the true loop of a general device, then the subpackage
    "general.loop",
    "general",
    # the true loop's stability atlas (Dask only inside atlas.run's parallel path)
    "atlas.grid",
    "atlas.compute",
    "atlas.store",
    "atlas.run",
    "atlas",
    # figures
    "figures.style",
    "figures.schematics",
    "figures.plots",
    "figures.atlas_map",
    "figures.output",
    "figures",
    # the toy: scene -> the one engine -> verdicts -> runs -> the 1-D analysis -> plots, window
    "toy.scene",
    "toy.engine",
    "toy.verdict",
    "toy.trace",
    "toy.line",
    "toy.exact_line",
    "toy.plots",
    "toy.pop_through",
    "toy.coupling_map",
    "toy.recording",
    "toy.panels",
    "toy.sound",
    "toy.window",
    "toy.replay",
    "toy.figure_files",
    "toy.__main__",
    "toy",
    # the command line reaches every layer (``figures`` writes the toy chapter's figures too)
    "cli",
    "__main__",
]


def _name(path):
    """Dotted module name below ``twoport`` of a file (``''`` for the package itself)."""
    parts = list(path.relative_to(PKG).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _resolve(parts):
    """The module a dotted target names: the longest prefix that is a module (else a name in it)."""
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in MODULES:
            return ".".join(parts[:k])
    return ""


def _imports(name):
    """Modules of the package that module ``name`` imports (relative and ``twoport.`` imports,
    anywhere)."""
    path = MODULES[name]
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    package = [p for p in package if p]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
            elif (node.module or "").split(".")[0] == "twoport":
                base = []
            else:
                continue
            mod = [p for p in (node.module or "").split(".") if p]
            if node.level == 0:
                mod = mod[1:]
            for alias in node.names:
                out.add(_resolve(base + mod + [alias.name]))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "twoport":
                    out.add(_resolve(parts[1:]))
    return out - {"", name}


def test_every_module_is_placed_in_the_order():
    modules = set(MODULES) - {""}
    assert modules == set(ORDER), modules ^ set(ORDER)
    assert len(ORDER) == len(set(ORDER))


@pytest.mark.parametrize("name", ORDER)
def test_module_imports_only_from_earlier_layers(name):
    later = set(ORDER[ORDER.index(name) :])
    bad = _imports(name) & later
    assert not bad, f"{name} imports {sorted(bad)}, which are not before it"


def test_the_walk_sees_subpackage_imports():
    # the resolver itself: relative imports of one and two levels, from a package and a module
    assert {
        "sampled.interfaces",
        "sampled.terminations",
        "_validate",
        "device",
        "discrete",
    } <= _imports("sampled.plant")
    assert "sampled.search" in _imports("sampled")
    assert "figures.output" in _imports("toy.plots")
    assert "sampled" in _imports("toy.scene")
    assert "sampled.timeseries" in _imports("toy.verdict")


def test_core_import_pulls_in_no_plotting_physics_or_control():
    code = (
        "import sys, twoport, twoport.cli; "
        "print(sorted(m for m in ('matplotlib', 'pymunk', 'pygame', 'control', 'schemdraw') "
        "if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "[]", out
