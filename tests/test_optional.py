"""A missing optional package is reported one way (twoport._optional.require), naming the extra."""

import ast
import os
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

from twoport._optional import MissingExtra, require


def test_an_installed_module_is_returned():
    import math

    assert require("math", "twoport.figures", "figures") is math
    assert require("os.path", "twoport.figures", "figures").join("a", "b") == "a/b"


@pytest.mark.parametrize(
    "module, by, extra, message",
    [
        (
            "twoport_absent_pkg",
            "twoport.figures",
            "figures",
            "twoport.figures needs twoport_absent_pkg: pip install 'twoport[figures]'",
        ),
        (
            "twoport_absent_pkg.sub",
            "twoport.toy",
            "toy",
            "twoport.toy needs twoport_absent_pkg: pip install 'twoport[toy]'",
        ),
        (
            "twoport_absent_pkg",
            "twoport.sampled",
            None,
            "twoport.sampled needs twoport_absent_pkg: pip install twoport_absent_pkg",
        ),
    ],
)
def test_a_missing_package_names_the_wing_and_the_install_command(module, by, extra, message):
    with pytest.raises(ImportError) as info:
        require(module, by, extra)
    assert str(info.value) == message
    assert info.value.name == "twoport_absent_pkg"


def test_a_missing_submodule_of_an_installed_package_is_reported_too():
    with pytest.raises(
        ImportError, match=r"^twoport.figures needs json: pip install 'twoport\[figures\]'$"
    ):
        require("json.no_such_submodule", "twoport.figures", "figures")


def test_an_import_error_inside_an_installed_package_propagates_unchanged(tmp_path, monkeypatch):
    # the package is there, but it needs something that is not: that is not "install
    # twoport[figures]"
    (tmp_path / "twoport_broken_pkg.py").write_text("import twoport_deeper_absent\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(ModuleNotFoundError) as info:
        require("twoport_broken_pkg", "twoport.figures", "figures")
    assert info.value.name == "twoport_deeper_absent"


#: A fresh interpreter in which the packages of TWOPORT_TEST_BLOCK are not installed, as far as
#: the import system can tell: every finder of sys.meta_path answers "not found" for them (what
#: a venv without them answers), set up by a sitecustomize before any program code runs.
_SITECUSTOMIZE = textwrap.dedent("""
    import os, sys
    BLOCKED = set(os.environ["TWOPORT_TEST_BLOCK"].split(","))
    class _Hidden:
        def __init__(self, finder):
            self._finder = finder
        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in BLOCKED:
                return None
            return self._finder.find_spec(name, path, target)
        def __getattr__(self, attr):
            return getattr(self._finder, attr)
    sys.meta_path[:] = [_Hidden(f) for f in sys.meta_path]
""")

PKG = Path(__file__).resolve().parents[1] / "pkg"


def _env(tmp_path, blocked, extra_path=()):
    site = tmp_path / "blocker"
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text(_SITECUSTOMIZE)
    env = dict(os.environ, TWOPORT_TEST_BLOCK=blocked, MPLBACKEND="Agg")
    env.update(SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    env["PYTHONPATH"] = os.pathsep.join([*map(str, extra_path), str(site), str(PKG)])
    return env


def _run_without(blocked, code, tmp_path):
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        env=_env(tmp_path, blocked),
        cwd=tmp_path,
    )


def _command_without(blocked, args, tmp_path, extra_path=()):
    return subprocess.run(
        [sys.executable, *args],
        capture_output=True,
        text=True,
        env=_env(tmp_path, blocked, extra_path),
        cwd=tmp_path,
        timeout=120,
    )


def test_the_blocker_hides_the_package_as_an_absent_one(tmp_path):
    # the oracle of the tests below: an absent package is not found, its neighbours are
    r = _run_without(
        "matplotlib",
        """
        import importlib.util, json
        print(importlib.util.find_spec("matplotlib"), importlib.util.find_spec("json") is None)
        try:
            import matplotlib.pyplot
        except ModuleNotFoundError as e:
            print(e.name)
    """,
        tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["None", "False", "matplotlib"]


def test_figures_without_matplotlib_says_install_the_figures_extra(tmp_path):
    r = _run_without("matplotlib", "import twoport.figures", tmp_path)
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1] == (
        "twoport._optional.MissingExtra: twoport.figures needs matplotlib: "
        "pip install 'twoport[figures]'"
    )


def test_a_missing_extra_is_an_import_error():
    assert issubclass(MissingExtra, ImportError)
    with pytest.raises(MissingExtra):
        require("twoport_absent_pkg", "twoport.figures", "figures")


def test_the_schematics_without_schemdraw_say_install_the_figures_extra(tmp_path):
    r = _run_without(
        "schemdraw",
        """
        import twoport.figures as f
        f.bound12_plot(0.1, 1.0, 1e-3, n=50)  # the plots need matplotlib only
        try:
            f.fig1_haptic_simulation()
        except ImportError as e:
            print(e)
    """,
        tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "twoport.figures needs schemdraw: pip install 'twoport[figures]'"


def test_the_notebook_toy_without_anywidget_says_install_the_notebook_extra(tmp_path):
    pytest.importorskip("pymunk")
    r = _run_without(
        "anywidget",
        """
        from twoport import toy
        session = toy.ToySession()  # the Python side needs no widget library
        try:
            toy.notebook_toy()
        except ImportError as e:
            print(e)
    """,
        tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == (
        "twoport.toy.notebook_toy needs anywidget: pip install 'twoport[notebook]'"
    )


#: Library entry points that need an extra: (blocked package, code, the one message).
LIBRARY = [
    (
        "pymunk",
        "from twoport import toy; toy.notebook_toy()",
        "twoport.toy.notebook_toy needs pymunk: pip install 'twoport[notebook]'",
    ),
    (
        "pymunk",
        "from twoport import toy; toy.run(toy.push_scenario())",
        "twoport.toy needs pymunk: pip install 'twoport[toy]'",
    ),
    (
        "pymunk",
        "from twoport import toy; toy.Engine(toy.Scenario(hand=((0.0, -0.02, 0.0),)))",
        "twoport.toy needs pymunk: pip install 'twoport[toy]'",
    ),
    (
        "pygame",
        "from twoport.toy.window import run_window; run_window(max_frames=1)",
        "the toy's window (twoport.toy.window) needs pygame: pip install 'twoport[toy]'",
    ),
    (
        "matplotlib",
        "import twoport.toy.plots",
        "twoport.toy.plots needs matplotlib: pip install 'twoport[figures]'",
    ),
    (
        "control",
        "import twoport; twoport.device_tf(0.1, 1.0, 1e-3)",
        "twoport.device_tf needs control: pip install 'twoport[control]'",
    ),
    (
        "distributed",
        """
        from twoport import atlas
        spec = atlas.impedance_atlas(0.1, 1.0, 1e-3, [100.0, 200.0], [1.0])
        atlas.run_atlas(spec, "a.npz", progress=False)
        """,
        "twoport.atlas (parallel mode; --serial needs no Dask) needs distributed: "
        "pip install 'twoport[atlas]'",
    ),
]


@pytest.mark.parametrize("blocked, code, message", LIBRARY, ids=[c[0] for c in LIBRARY])
def test_each_library_entry_point_raises_one_import_error_naming_the_extra(
    blocked, code, message, tmp_path
):
    wrapped = f"""
try:
{textwrap.indent(textwrap.dedent(code).strip(), "    ")}
except ImportError as e:
    print(type(e).__name__, e.name, "|", e)
"""
    r = _run_without(blocked, wrapped, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == f"MissingExtra {blocked} | {message}"


#: Command lines that need an extra: (blocked package, argv after the interpreter, the one line).
COMMANDS = [
    (
        "matplotlib",
        ["-m", "twoport", "figures", "--out", "figs"],
        "twoport.figures needs matplotlib: pip install 'twoport[figures]'",
    ),
    (
        "schemdraw",
        ["-m", "twoport", "figures", "--out", "figs"],
        "twoport.figures needs schemdraw: pip install 'twoport[figures]'",
    ),
    (
        "pymunk",
        ["-m", "twoport.toy", "--frames", "2"],
        "twoport.toy needs pymunk: pip install 'twoport[toy]'",
    ),
    (
        "pygame",
        ["-m", "twoport.toy", "--frames", "2"],
        "the toy's window (twoport.toy.window) needs pygame: pip install 'twoport[toy]'",
    ),
    (
        "dask",
        ["-m", "twoport", "atlas", "impedance", "--m", "0.1", "--b", "1", "--T", "0.001"]
        + ["--k-c", "100,200", "--b-c", "1", "--out", "a.npz", "--quiet"],
        "twoport.atlas (parallel mode; --serial needs no Dask) needs dask: "
        "pip install 'twoport[atlas]' (or run with --serial)",
    ),
]


@pytest.mark.parametrize(
    "blocked, args, line", COMMANDS, ids=[f"{c[1][1]}-{c[0]}" for c in COMMANDS]
)
def test_each_command_prints_one_line_naming_the_extra_and_exits_2(blocked, args, line, tmp_path):
    r = _command_without(blocked, args, tmp_path)
    assert (r.returncode, r.stdout, r.stderr) == (2, "", f"error: {line}\n")


def _requires():
    """Every ``require(module, by, extra)`` and ``checked_pymunk(by, extra)`` call of the
    package: (top-level package, extra)."""
    out = set()
    for path in (PKG / "twoport").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (
                isinstance(node, ast.Call)
                and getattr(node.func, "id", None) == "require"
                and len(node.args) == 3
                and isinstance(node.args[2], ast.Constant)
            ):
                out.add((node.args[0].value.split(".")[0], node.args[2].value))
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "checked_pymunk":
                # the toy's pymunk: checked_pymunk(by="twoport.toy", extra="toy")
                extra = node.args[1].value if len(node.args) == 2 else "toy"
                out.add(("pymunk", extra))
    return out


#: Packages installed by another requirement of the same extra (anywidget needs traitlets).
_VIA = {"traitlets": "anywidget"}


def test_each_extra_pulls_in_everything_its_feature_requires():
    extras = tomllib.loads((PKG.parent / "pyproject.toml").read_text(encoding="utf-8"))["project"][
        "optional-dependencies"
    ]
    names = {extra: {Requirement(r).name for r in reqs} for extra, reqs in extras.items()}
    found = _requires()
    assert ("pymunk", "notebook") in found and ("pymunk", "toy") in found  # the walk sees them
    for package, extra in found:
        if extra is None:  # no extra: the caller's own object needs it (a scikit-rf Network)
            continue
        assert _VIA.get(package, package) in names[extra], (package, extra)


#: Everything optional, for "each extra alone runs its feature": block all but the extra's own.
_ALL_OPTIONAL = {"matplotlib", "schemdraw", "control", "pymunk", "pygame", "dask", "distributed"}
_ALL_OPTIONAL |= {"anywidget", "ipywidgets", "skrf"}


def test_the_toy_extra_alone_runs_the_window(tmp_path):
    pytest.importorskip("pymunk")
    pytest.importorskip("pygame")
    blocked = ",".join(sorted(_ALL_OPTIONAL - {"pymunk", "pygame"}))
    r = _command_without(blocked, ["-m", "twoport.toy", "--frames", "5"], tmp_path)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert r.stdout.startswith("5 frames, ")


def test_the_notebook_extra_alone_runs_the_notebook_toy(tmp_path):
    pytest.importorskip("pymunk")
    pytest.importorskip("anywidget")
    blocked = ",".join(sorted(_ALL_OPTIONAL - {"pymunk", "anywidget", "ipywidgets"}))
    r = _run_without(
        blocked,
        """
        from twoport import toy
        w = toy.notebook_toy()
        w.session  # the engine behind the canvas
        print(type(w).__name__)
    """,
        tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "NotebookToy"
