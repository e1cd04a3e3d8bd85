"""Checks of the built book (_build/html): run after `make book` (.ci/run does).

Skipped, with the reason, when the book has not been built.
"""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
CHAPTERS = ["intro", "twoports", "device", "impedance", "admittance", "duality", "zwidth",
            "sampled_data", "toy", "errata", "equation_index", "bibliography"]

pytestmark = pytest.mark.skipif(not (HTML / "book" / "intro.html").exists(),
                                reason="book not built: run `make book` first")


def _pages():
    return {p.stem: p.read_text(encoding="utf-8") for p in (HTML / "book").glob("*.html")}


def test_every_chapter_is_built():
    pages = _pages()
    missing = [c for c in CHAPTERS if c not in pages]
    assert not missing, f"chapters missing from the build: {missing}"


def test_every_equation_and_figure_has_exactly_one_target():
    pages = _pages()
    ids = {}
    for name, text in pages.items():
        for m in re.finditer(r'id="((?:eq|fig-paper)-\d+)"', text):
            ids.setdefault(m.group(1), []).append(name)
    for n in range(1, 22):
        assert len(ids.get(f"eq-{n}", [])) == 1, f"eq-{n}: {ids.get(f'eq-{n}')}"
    for n in range(1, 7):
        assert len(ids.get(f"fig-paper-{n}", [])) == 1, f"fig-paper-{n}: {ids.get(f'fig-paper-{n}')}"


def test_equation_index_links_every_equation_and_figure():
    text = _pages()["equation_index"]
    for n in range(1, 22):
        assert re.search(rf'href="[a-z_]+\.html#eq-{n}"', text), f"index does not link eq-{n}"
    for n in range(1, 7):
        assert re.search(rf'href="[a-z_]+\.html#fig-paper-{n}"', text), f"index does not link fig-paper-{n}"


def test_no_error_output_in_pages():
    for name, text in _pages().items():
        assert "Traceback (most recent call last)" not in text, name
        assert 'class="output traceback' not in text, name


def test_figures_are_png_not_svg():
    images = list((HTML / "_images").glob("*"))
    assert images, "no images in the build"
    assert not [p for p in images if p.suffix == ".svg"], "SVG images found"
