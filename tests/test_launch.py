"""Launch buttons and install cells appear only with a published repository address.

The address is set once, as ``repository: url:`` in ``_config.yml``; ``book/_ext/launch.py``
hides the launch buttons and the notebooks' install cells while it is empty (a reader on
Binder or Colab would meet a dead link).  These tests build a two-page book with the real
configuration's launch settings and extensions, once without the address and once with one,
and read the HTML: the buttons and the install cells are there exactly when the address is.
``tests/test_built_book.py`` checks the real build against the address it was built with.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
JUPYTER_BOOK = Path(sys.executable).with_name("jupyter-book")

pytestmark = pytest.mark.skipif(
    not JUPYTER_BOOK.exists(), reason="jupyter-book is not installed next to this Python"
)

#: Code cells of the small book's notebook: a guarded install (by what it does), one tagged
#: ``install``, and an ordinary one.
PIP_CELL = 'try:\n    import nothing_here\nexcept ImportError:\n    %pip install "nothing_here"'
TAGGED_CELL = "print('installed')"
PLAIN_CELL = "answer = 6 * 7"


def _build(tmp_path: Path, url: str) -> dict[str, str]:
    book = tmp_path / ("published" if url else "unpublished")
    book.mkdir()
    ext = CONFIG["sphinx"]["local_extensions"]
    config = {
        "title": "launch test",
        "only_build_toc_files": True,
        "execute": {"execute_notebooks": "off"},
        "sphinx": {
            "local_extensions": {
                name: str(ROOT / ext[name]) for name in ("launch", "quiet_console")
            }
        },
        "repository": {**CONFIG["repository"], "url": url},
        "launch_buttons": CONFIG["launch_buttons"],
    }
    (book / "_config.yml").write_text(yaml.safe_dump(config), encoding="utf-8")
    (book / "_toc.yml").write_text("format: jb-book\nroot: intro\nchapters:\n  - file: nb\n")
    (book / "intro.md").write_text("# Intro\n\nA page.\n")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nb.metadata["language_info"] = {"name": "python"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# A chapter"),
        nbformat.v4.new_code_cell(PIP_CELL),
        nbformat.v4.new_code_cell(TAGGED_CELL, metadata={"tags": ["install"]}),
        nbformat.v4.new_code_cell(PLAIN_CELL),
    ]
    nbformat.write(nb, book / "nb.ipynb")
    out = subprocess.run(
        [str(JUPYTER_BOOK), "build", str(book), "-W", "-n"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    html = book / "_build" / "html"
    pages = {p.stem: p.read_text(encoding="utf-8") for p in html.glob("*.html")}
    shutil.rmtree(book / "_build" / ".doctrees", ignore_errors=True)
    return pages


def _text_of_code(html: str) -> str:
    from bs4 import BeautifulSoup

    soup = BeautifulSoup(html, "html.parser")
    return "\n".join(pre.get_text() for pre in soup.select("div.cell_input pre"))


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("launch")
    return {
        "unpublished": _build(tmp, ""),
        "published": _build(tmp, "https://github.com/someone/somebook"),
    }


def test_the_real_config_sets_the_address_in_one_place():
    assert "url" in CONFIG["repository"]
    assert CONFIG["launch_buttons"]["binderhub_url"] and CONFIG["launch_buttons"]["colab_url"]
    assert {"launch", "quiet_console"} <= set(CONFIG["sphinx"]["local_extensions"])


def test_without_an_address_no_launch_button_and_no_install_cell(built):
    page = built["unpublished"]["nb"]
    assert "mybinder.org" not in page and "colab.research.google.com" not in page
    code = _text_of_code(page)
    assert "%pip install" not in code, "a cell that runs %pip install is shown"
    assert TAGGED_CELL not in code, "a cell tagged install is shown"
    assert PLAIN_CELL in code, "an ordinary cell went missing"


def test_with_an_address_the_buttons_point_there_and_the_cells_are_shown(built):
    page = built["published"]["nb"]
    assert "mybinder.org/v2/gh/someone/somebook/" in page
    assert "colab.research.google.com/github/someone/somebook/" in page
    code = _text_of_code(page)
    assert "%pip install" in code and TAGGED_CELL in code and PLAIN_CELL in code


@pytest.mark.parametrize("which", ["unpublished", "published"])
def test_each_script_once(built, which):
    for name, page in built[which].items():
        assert page.count("const THEBE_JS_URL") <= 1, name
