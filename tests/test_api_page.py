"""The built API reference (book/api.md): an anchor ``twoport.NAME`` for every public name.

Skipped when the book has not been built, unless ``TWOPORT_REQUIRE_BOOK=1``
(`make check-book`): then a missing build fails.
"""

import os
import re
from pathlib import Path

import pytest

import twoport
import twoport.general
import twoport.sampled

PAGE = Path(__file__).resolve().parents[1] / "_build" / "html" / "book" / "api.html"
_BUILT = PAGE.exists()
if not _BUILT and os.environ.get("TWOPORT_REQUIRE_BOOK") == "1":
    raise RuntimeError("TWOPORT_REQUIRE_BOOK=1 but the API page is not built")
pytestmark = [
    pytest.mark.built_book,
    pytest.mark.skipif(not _BUILT, reason="book not built: run `make book` first"),
]


def _modules():
    mods = [
        ("twoport", twoport),
        ("twoport.sampled", twoport.sampled),
        ("twoport.general", twoport.general),
    ]
    try:
        import twoport.toy as toy
    except ImportError:  # the toy extra is not installed
        return mods
    return mods + [("twoport.toy", toy)]


@pytest.mark.parametrize("prefix,module", _modules(), ids=lambda x: x if isinstance(x, str) else "")
def test_every_public_name_has_an_anchor(prefix, module):
    ids = set(re.findall(r'id="([^"]+)"', PAGE.read_text(encoding="utf-8")))
    missing = [n for n in module.__all__ if f"{prefix}.{n}" not in ids]
    assert not missing, f"{prefix}: no API entry for {missing}"
