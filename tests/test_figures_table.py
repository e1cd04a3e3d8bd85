"""twoport.figures.table: the book's one table format (issue 26).

The HTML is read back with the standard library's parser (not with the helper's own code): one
header row and no index column, math headers as Sphinx's inline-math spans, numbers formatted per
column and right-aligned, words instead of True/False, a dash for a missing value.
"""

from __future__ import annotations

from html.parser import HTMLParser

import numpy as np
import pytest

pytest.importorskip("matplotlib")
from twoport.figures import Table, table  # noqa: E402


class _Cells(HTMLParser):
    """Rows of (tag, text, style, inner span classes) from an HTML table."""

    def __init__(self):
        super().__init__()
        self.rows, self._cell, self.spans = [], None, []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th"):
            self._cell = [tag, "", a.get("style", "")]
        elif tag == "span" and self._cell is not None:
            self.spans.append(a.get("class", ""))

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.rows[-1].append(tuple(self._cell))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data


def _parse(t):
    p = _Cells()
    p.feed(t._repr_html_())
    return p


def test_table_html_header_numbers_words_and_no_index():
    t = table(
        [["stiffest", 9350.5606, np.True_, 1], ["1 % stiffer", 9444.0662, False, None]],
        ["coupling", "$k_{c,\\max}$ (N/m)", "stable", "n"],
        formats=[None, ".6g", None, None],
    )
    assert isinstance(t, Table)
    p = _parse(t)
    assert len(p.rows) == 3  # one header row, two rows: no index header row
    assert [c[0] for c in p.rows[0]] == ["th"] * 4
    assert [c[1] for c in p.rows[0]] == ["coupling", "\\(k_{c,\\max}\\) (N/m)", "stable", "n"]
    assert p.spans == ["math notranslate nohighlight"]
    assert [c[1] for c in p.rows[1]] == ["stiffest", "9350.56", "yes", "1"]
    assert [c[1] for c in p.rows[2]] == ["1 % stiffer", "9444.07", "no", "\u2013"]
    # numbers right-aligned, words left-aligned, the header as its column
    assert [("right" in c[2]) for c in p.rows[1]] == [False, True, False, True]
    assert [("right" in c[2]) for c in p.rows[0]] == [False, True, False, True]
    assert "True" not in t._repr_html_() and "False" not in t._repr_html_()


def test_table_text_escapes_html_and_keeps_words():
    t = table([["<b>", 0.5]], ["a & b", "x"], words=("stable", "unstable"))
    html = t._repr_html_()
    assert "&lt;b&gt;" in html and "a &amp; b" in html and "<b>" not in html
    assert repr(t).splitlines()[2].split() == ["<b>", "0.5"]


def test_table_words_and_dict_formats():
    p = _parse(table([[True, 1.23456], [False, float("nan")]], ["ok", "v"], formats={1: ".2f"},
                     words=("stable", "unstable")))
    assert [[c[1] for c in r] for r in p.rows[1:]] == [["stable", "1.23"], ["unstable", "\u2013"]]


@pytest.mark.parametrize(
    "kwargs, word",
    [
        (dict(rows=[[1, 2]], columns=["a"]), "rows[0]"),
        (dict(rows=[[1]], columns=["a"], formats=[None, None]), "formats"),
        (dict(rows=[[1]], columns=["a"], formats={3: ".2f"}), "formats"),
        (dict(rows=[["$x"]], columns=["a"]), "unmatched"),
    ],
)
def test_table_bad_input_names_the_parameter(kwargs, word):
    with pytest.raises(ValueError, match=word.replace("[", r"\[").replace("]", r"\]")):
        table(**kwargs)
