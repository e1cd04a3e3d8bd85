"""A missing optional package is reported one way (twoport._optional.require), naming the extra."""

import subprocess
import sys
import textwrap

import pytest

from twoport._optional import require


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


_BLOCK = textwrap.dedent("""
    import importlib.abc, sys
    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] == {blocked!r}:
                raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
    sys.meta_path.insert(0, Block())
""")


def _run_without(blocked, code):
    src = _BLOCK.format(blocked=blocked) + textwrap.dedent(code)
    return subprocess.run([sys.executable, "-c", src], capture_output=True, text=True)


def test_figures_without_matplotlib_says_install_the_figures_extra():
    r = _run_without("matplotlib", "import twoport.figures")
    assert r.returncode == 1
    assert r.stderr.strip().splitlines()[-1] == (
        "ImportError: twoport.figures needs matplotlib: pip install 'twoport[figures]'"
    )


def test_the_schematics_without_schemdraw_say_install_the_figures_extra():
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
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "twoport.figures needs schemdraw: pip install 'twoport[figures]'"


def test_the_notebook_toy_without_anywidget_says_install_the_notebook_extra():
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
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == (
        "twoport.toy.notebook_toy needs anywidget: pip install 'twoport[notebook]'"
    )
