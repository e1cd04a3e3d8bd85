"""The library's layering, written down once: ORDER below.

Each module imports only from modules before it in ORDER (so there is no
import circle and no import from a lower layer to a higher one), every
module of the package and of its subpackages is placed in ORDER, and the
core (``import twoport``) and the CLI's design and check load neither scipy
nor matplotlib, pymunk, pygame or python-control.
"""

import ast
import subprocess
import sys
import textwrap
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
    "scalar",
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
    "sampled.passivity_control",
    "sampled.search",
    "sampled.devices",
    "sampled",
    # general devices' subpackage: re-exports the true loop's device-first calls
    "general",
    # designs out: the coupling's difference equation (from the sampled controller), C, JSON
    "export",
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
    # the toy: pymunk's checked C API -> scene -> the one engine -> verdicts -> runs -> the 1-D
    # analysis -> plots, window
    "toy.chipmunk",
    "toy.scene",
    "toy.engine",
    "toy.verdict",
    "toy.trace",
    "toy.line",
    "toy.exact_line",
    "toy.plots",
    "toy.pop_through",
    "toy.coupling_map",
    "toy.session",
    "toy.recording",
    "toy.panels",
    "toy.sound",
    "toy.window",
    "toy.replay",
    "toy.widget",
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


_HEAVY = "('scipy', 'matplotlib', 'pymunk', 'pygame', 'control', 'schemdraw')"


def _loaded_after(code, heavy=_HEAVY):
    """Which heavy packages a fresh interpreter has imported after running ``code``."""
    code += f"\nimport sys; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    return out.strip().splitlines()[-1]


def test_core_import_pulls_in_no_scipy_plotting_physics_or_control():
    # numpy only: the sampled subpackage is imported too, and it imports scipy only to search
    assert _loaded_after("import twoport, twoport.cli") == "[]"


def test_the_toy_imports_no_widget_library_window_or_plotting():
    # pymunk at call time, pygame only in the window, anywidget (and with it ipywidgets and
    # traitlets) only when twoport.toy.notebook_toy is called
    pytest.importorskip("pymunk")
    heavy = "('matplotlib', 'pymunk', 'pygame', 'anywidget', 'ipywidgets', 'traitlets', 'comm')"
    assert _loaded_after("import twoport.toy, twoport.toy.widget", heavy) == "[]"


@pytest.mark.parametrize(
    "args",
    [
        "design impedance --m 0.1 --b 1 --T 0.001",
        "design impedance --m 0.1 --b 1 --T 0.001 --b-c 9.5",
        "check impedance --m 0.1 --b 1 --T 0.001 --k-c 8000 --b-c 10",
        "design admittance --m 0.1 --b 1 --T 0.001 --k-p 20 --k-i 500 --m-c inf",
        "check admittance --m 0.1 --b 1 --T 0.001 --k-p 20 --k-i 500 --m-c inf --b-c 4000",
    ],
)
def test_the_cli_designs_and_checks_with_numpy_only(args):
    # the refinement of the designs is the core's own bounded Brent minimiser, not scipy's
    code = f"import twoport.cli; assert twoport.cli.main({args.split()!r}) in (0, None)"
    assert _loaded_after(code) == "[]"


def test_the_sampled_wing_is_imported_on_first_use():
    code = textwrap.dedent("""
        import sys, twoport as tp
        print("twoport.sampled" in sys.modules, "sampled" in dir(tp), "sampled" in tp.__all__)
        human = tp.sampled.Human(0.1, 1.0, 10.0)
        from twoport import sampled
        print("twoport.sampled" in sys.modules, sampled is tp.sampled, type(human).__name__)
        try:
            tp.no_such_name
        except AttributeError as e:
            print(e)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.splitlines() == [
        "False True True",
        "True True Human",
        "module 'twoport' has no attribute 'no_such_name'",
    ]


def test_the_sampled_loop_runs_without_scipy_and_its_search_says_what_is_missing():
    blocked = textwrap.dedent("""
        import importlib.abc, sys
        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0] == "scipy":
                    raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        sys.meta_path.insert(0, Block())
        from twoport import sampled as sim
        iface = sim.ImpedanceInterface(0.1, 1.0, 1e-3, 5000.0, 10.0)
        r = sim.simulate_loop(iface, sim.Human(0.1, 5.0, 100.0), sim.Environment("rigid"), 0.1,
                              x0=-0.01)
        print(sim.closed_loop_poles(iface, sim.Human(), sim.Environment("rigid")).stable)
        try:
            sim.worst_termination(iface)
        except ImportError as e:
            print(e)
    """)
    out = subprocess.run([sys.executable, "-c", blocked], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == [
        "True",
        "twoport.sampled needs scipy: pip install scipy",
    ]
