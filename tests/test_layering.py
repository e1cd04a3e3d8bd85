"""The library's layering: each module imports only from modules before it, and the
core never imports matplotlib, pymunk, pygame or python-control at import time."""
import ast
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "pkg" / "twoport"

#: Import order, lowest layer first (DEVELOPERS.md: algebra -> discretisation -> device and
#: displays -> design, Z-width, simulation -> figures, CLI, toy).
ORDER = ["_validate", "immittance", "llewellyn", "discrete", "device", "impedance", "admittance",
         "duality", "defaults", "design", "zwidth", "passivity", "simulate", "line_trace", "figures", "cli", "toy_sim",
         "toy_window", "toy", "toy_plots", "__main__"]


def _relative_imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                out.add(node.module.split(".")[0])
            else:
                out.update(a.name for a in node.names)
    return out


def test_every_module_is_placed_in_the_order():
    modules = {p.stem for p in PKG.glob("*.py")} - {"__init__"}
    assert modules == set(ORDER), modules ^ set(ORDER)


@pytest.mark.parametrize("name", ORDER)
def test_module_imports_only_from_earlier_layers(name):
    later = set(ORDER[ORDER.index(name):])
    bad = _relative_imports(PKG / f"{name}.py") & later
    assert not bad, f"{name} imports {bad}, which are not before it"


def test_core_import_pulls_in_no_plotting_physics_or_control():
    code = ("import sys, twoport, twoport.cli; "
            "print(sorted(m for m in ('matplotlib', 'pymunk', 'pygame', 'control', 'schemdraw') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out
