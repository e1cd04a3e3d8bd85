"""The built API reference (book/api*.md): an anchor ``twoport.NAME`` for every public name,
on the page of its part, and no page too long to read.

Skipped when the book has not been built, unless ``TWOPORT_REQUIRE_BOOK=1``
(`make check-book`): then a missing build fails.
"""

import importlib
import os
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parents[1] / "_build" / "html" / "book"
PAGE = BOOK / "api.html"
_BUILT = PAGE.exists()
if not _BUILT and os.environ.get("TWOPORT_REQUIRE_BOOK") == "1":
    raise RuntimeError("TWOPORT_REQUIRE_BOOK=1 but the API page is not built")
pytestmark = [
    pytest.mark.built_book,
    pytest.mark.skipif(not _BUILT, reason="book not built: run `make book` first"),
]

#: Each part of the library and the API pages that document it (the core, sampled and the toy
#: span two pages each).
PARTS = {
    "twoport": ("api_core", "api_displays"),
    "twoport.sampled": ("api_sampled", "api_sampled_search"),
    "twoport.general": ("api_general",),
    "twoport.toy": ("api_toy", "api_toy_runs"),
    "twoport.atlas": ("api_atlas",),
    "twoport.figures": ("api_figures",),
    "twoport.cli": ("api_cli",),
}


def _ids(page):
    return set(re.findall(r'id="([^"]+)"', (BOOK / f"{page}.html").read_text(encoding="utf-8")))


def _modules():
    for prefix in PARTS:
        if prefix == "twoport.cli":
            continue
        try:
            yield prefix, importlib.import_module(prefix)
        except ImportError:  # an extra (toy, atlas, figures) is not installed
            continue


@pytest.mark.parametrize(
    "prefix,module", list(_modules()), ids=lambda x: x if isinstance(x, str) else ""
)
def test_every_public_name_has_an_anchor_on_its_part_page(prefix, module):
    ids = set().union(*(_ids(p) for p in PARTS[prefix]))
    # a subpackage named in __all__ (twoport.sampled) has its anchor on its own part's page
    subpackages = {f"{prefix}.{n}" for n in module.__all__ if f"{prefix}.{n}" in PARTS}
    ids |= {name for name in subpackages if name in _ids(PARTS[name][0])}
    missing = [n for n in module.__all__ if f"{prefix}.{n}" not in ids]
    assert not missing, f"{prefix}: no API entry for {missing}"


def test_the_cli_has_its_page():
    assert {"twoport.cli.main", "twoport.cli.run"} <= _ids("api_cli")


def test_the_overview_links_every_part_page():
    html = PAGE.read_text(encoding="utf-8")
    pages = {p for ps in PARTS.values() for p in ps}
    missing = [p for p in sorted(pages) if f'href="{p}.html"' not in html]
    assert not missing, f"api.html links no {missing}"


#: Attribute entries the API pages still show without a description: fields that neither have
#: a docstring of their own nor are named in their class's description (book/_ext/api_data.py
#: fills the others from it).  They need a line in pkg's docstrings; lower this as they get one.
MAX_BARE_ATTRIBUTES = 67


def test_attributes_are_described():
    from bs4 import BeautifulSoup

    bare, total = [], 0
    for pages in PARTS.values():
        for page in pages:
            soup = BeautifulSoup((BOOK / f"{page}.html").read_text(encoding="utf-8"), "html.parser")
            for dl in soup.select("dl.py.attribute, dl.py.property"):
                total += 1
                dd = dl.find("dd")
                if not (dd and dd.get_text(strip=True)):
                    bare.append(dl.find("dt").get("id"))
    assert total >= 150, total
    assert len(bare) <= MAX_BARE_ATTRIBUTES, f"{len(bare)} of {total} bare: {bare}"
