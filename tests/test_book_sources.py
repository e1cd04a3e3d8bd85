"""The book's sources are ready for readers who are not in this repository.

* No control characters in any page or notebook source: a ``"\\beta"`` written
  without a raw string becomes a backspace + ``eta`` and MathJax reports a TeX
  error (the browser test found three such equations).
* Every notebook starts (first code cell) with the guarded install cell: it
  does nothing where ``twoport`` imports, and otherwise ``%pip install``\\ s the
  library with the book's extras from the repository configured in
  ``_config.yml``, the same address the Binder and Colab launch buttons use.
  The cell is tagged ``hide-output`` and stored without output.  While that address is
  empty (not published), the built book drops the install cells and the launch buttons
  (``book/_ext/launch.py``), so the address the cells carry is not shown to anyone.
* ``_config.yml`` configures the launch buttons, keeps thebe off, and serves
  MathJax from the book (``sphinx-mathjax-offline``).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
CONFIG = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
REPO = CONFIG["repository"]["url"] or ""
CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")


def _install_cell(path):
    nb = nbformat.read(path, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    return code[0]


def _cell_repo(source):
    """The address an install cell installs from: the configured one once it is set."""
    if REPO:
        return REPO
    m = re.search(r'REPO = "(https://github\.com/[\w.-]+/[\w.-]+)"', source)
    assert m, "the install cell names no repository"
    return m.group(1)


SOURCES = (
    sorted(BOOK.glob("*.md"))
    + NOTEBOOKS
    + [ROOT / "_config.yml", ROOT / "_toc.yml", ROOT / "README.md"]
)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.name)
def test_no_control_characters(path):
    if path.suffix == ".ipynb":
        nb = nbformat.read(path, as_version=4)
        texts = [(f"cell {i}", c.source) for i, c in enumerate(nb.cells)]
    else:
        texts = [("file", path.read_text(encoding="utf-8"))]
    bad = [
        (where, repr(m.group()), text[max(0, m.start() - 30) : m.end() + 10])
        for where, text in texts
        for m in CONTROL.finditer(text)
    ]
    assert not bad, bad


def test_config_launch_buttons_and_offline_mathjax():
    # empty until the repository is published (then no launch button is drawn)
    assert REPO == "" or re.fullmatch(r"https://github\.com/[\w.-]+/[\w.-]+", REPO), REPO
    assert CONFIG["repository"]["branch"] == "main"
    buttons = CONFIG["launch_buttons"]
    assert buttons["binderhub_url"] == "https://mybinder.org"
    assert buttons["colab_url"] == "https://colab.research.google.com"
    assert buttons["thebe"] is False
    assert "sphinx-mathjax-offline" in CONFIG["sphinx"]["extra_extensions"]
    # Binder builds from requirements.txt (which installs the library) with this Python.
    assert (ROOT / "runtime.txt").read_text().strip() == "python-3.11"
    assert "-e ." in (ROOT / "requirements.txt").read_text().split("\n")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_first_code_cell_is_the_guarded_install(path):
    cell = _install_cell(path)
    assert "hide-output" in cell.metadata.get("tags", [])
    assert cell.outputs == []
    lines = cell.source.splitlines()
    code = [line for line in lines if not line.lstrip().startswith("#")]
    assert code[:2] == ["try:", "    import twoport"]
    assert code[2] == "except ImportError:"
    assert f'REPO = "{_cell_repo(cell.source)}"' in cell.source
    assert '%pip install --quiet "twoport[figures,control,toy] @ git+{REPO}"' in cell.source


def test_install_cell_runs_pip_only_when_twoport_is_missing():
    """Run the cell in a real IPython shell, with ``%pip`` replaced by a recorder."""
    source = _install_cell(NOTEBOOKS[0]).source
    script = textwrap.dedent(f"""
        import json, sys
        from IPython.core.interactiveshell import InteractiveShell
        shell = InteractiveShell.instance()
        calls = []
        shell.register_magic_function(lambda line: calls.append(line), "line", "pip")
        cell = {source!r}
        first = shell.run_cell(cell)
        sys.modules["twoport"] = None          # now `import twoport` fails
        second = shell.run_cell(cell)
        print(json.dumps({{"calls": calls, "ok": [first.success, second.success]}}))
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["ok"] == [True, True]
    repo = _cell_repo(source)
    assert result["calls"] == [f'install --quiet "twoport[figures,control,toy] @ git+{repo}"']


def test_extras_named_by_the_install_cell_exist():
    import tomllib

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert {"figures", "control", "toy"} <= set(meta["optional-dependencies"])
    assert meta["name"] == "twoport"


_CITED_TEST = re.compile(r"tests/(test_\w+\.py)::(\w+)")


def _cited_tests():
    for path in sorted(BOOK.glob("*.md")) + NOTEBOOKS:
        for file, name in _CITED_TEST.findall(path.read_text(encoding="utf-8")):
            yield path.name, file, name


@pytest.mark.parametrize("page,file,name", sorted(set(_cited_tests())))
def test_every_test_the_book_cites_exists(page, file, name):
    """A page that says "pinned by tests/test_x.py::test_y" names a test that exists."""
    source = ROOT / "tests" / file
    assert source.exists(), f"{page} cites {file}, which does not exist"
    assert re.search(rf"^def {name}\(", source.read_text(encoding="utf-8"), re.M), (
        f"{page} cites {file}::{name}, which is not a test function there"
    )


# ------------------------------------------------------- what make check-book runs


def test_check_book_collects_every_built_book_test_file():
    """``make check-book`` collects only the files listed in the Makefile's ``BUILT_BOOK_TESTS``
    (collecting the whole suite to deselect it costs seconds): every test file that uses the
    ``built_book`` marker must be listed, and every listed file must use it."""
    make = (ROOT / "Makefile").read_text(encoding="utf-8").replace("\\\n", " ")
    listed = set(re.search(r"^BUILT_BOOK_TESTS\s*:=(.*)$", make, flags=re.M).group(1).split())
    marked = {
        f"tests/{p.name}"
        for p in sorted((ROOT / "tests").glob("test_*.py"))
        if re.search(r"\bpytest\.mark\.built_book\b", p.read_text(encoding="utf-8"))
    }
    assert marked and listed == marked
    assert "$(BUILT_BOOK_TESTS)" in make.split("\ncheck-book:")[1].split("\n\n")[0]


def _parallel_execution():
    sys.path.insert(0, str(BOOK / "_ext"))
    try:
        import parallel_execution
    finally:
        sys.path.pop(0)
    return parallel_execution


def test_notebooks_are_scheduled_by_their_stored_cell_timings(tmp_path):
    """The book's parallel execution starts the longest notebook first, its length the sum of the
    cell timings nbclient stored (``shell.execute_reply - iopub.execute_input``); a notebook
    without timings counts as longest."""
    stored_seconds = _parallel_execution().stored_seconds
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("text"), nbformat.v4.new_code_cell("1"),
                nbformat.v4.new_code_cell("2"), nbformat.v4.new_code_cell("3")]
    nb.cells[1].metadata["execution"] = {"iopub.execute_input": "2026-12-16T21:04:42.250000Z",
                                         "shell.execute_reply": "2026-12-16T21:04:43.500000Z"}
    nb.cells[2].metadata["execution"] = {"iopub.execute_input": "2026-12-16T21:04:59.000000Z",
                                         "shell.execute_reply": "2026-12-16T21:05:01.125000Z"}
    path = tmp_path / "timed.ipynb"
    nbformat.write(nb, path)
    assert stored_seconds(path) == pytest.approx(1.25 + 2.125, abs=1e-9)
    untimed = tmp_path / "untimed.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1")]), untimed)
    assert stored_seconds(untimed) == float("inf")
    for path in NOTEBOOKS:  # every chapter has been timed
        assert 0 < stored_seconds(path) < 600, path.name


def _numbered_chapters():
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text(encoding="utf-8"))
    return [c["file"] for p in toc["parts"] if p.get("numbered") for c in p["chapters"]]


_HIDDEN = {"hide-input", "remove-input", "remove-cell"}
# a call of the library as a reader would write it: tp.design_impedance(...), sim.closed_loop_poles(
_LIBRARY_CALL = re.compile(r"\b(tp|sim|g|toy|general|sampled)\.[A-Za-z_][\w.]*\(|\bline_trace\(")


@pytest.mark.parametrize("chapter", _numbered_chapters())
def test_every_numbered_chapter_shows_three_cells_that_call_the_library(chapter):
    """The code that teaches is shown: at least 3 visible code cells of each numbered chapter call
    the library (plotting and checking may be folded or removed)."""
    nb = json.loads((ROOT / f"{chapter}.ipynb").read_text(encoding="utf-8"))
    shown = [
        c for c in nb["cells"]
        if c["cell_type"] == "code"
        and not _HIDDEN & set(c.get("metadata", {}).get("tags", []))
        and _LIBRARY_CALL.search("".join(c["source"]))
    ]
    assert len(shown) >= 3, f"{chapter}: {len(shown)} shown code cells call the library"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_figure_is_a_glued_numbered_figure(path):
    """No figure is shown bare (without number and caption): a cell that draws one glues it
    (``glue(name, fig, display=False)``, shown by a ``{glue:figure}`` with ``:name:`` and caption)
    or its output is removed from the page."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    names = set(re.findall(r"```\{glue:figure\}\s+(\S+)\s*\n:name:", "\n".join(
        "".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")))
    for i, c in enumerate(nb["cells"]):
        if c["cell_type"] != "code" or {"remove-output", "remove-cell"} & set(
            c.get("metadata", {}).get("tags", [])
        ):
            continue
        for o in c.get("outputs", []):
            assert "image/png" not in o.get("data", {}), f"cell {i} shows a bare figure"
    glued = set(re.findall(r'glue\(\s*"([^"]+)"\s*,\s*fig', "\n".join(
        "".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")))
    assert glued <= names | {n for n in glued if "{" in n}, (
        f"glued figures without a numbered {{glue:figure}}: {sorted(glued - names)}")
