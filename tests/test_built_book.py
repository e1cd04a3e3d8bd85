"""Checks of the built book (_build/html): run by `make check-book` after the build.

Skipped, with the reason, when the book has not been built, unless
``TWOPORT_REQUIRE_BOOK=1`` (set by `make check-book`): then a missing build fails.
"""

import functools
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
CHAPTERS = [
    "intro",
    "twoports",
    "device",
    "impedance",
    "admittance",
    "duality",
    "zwidth",
    "sampled_data",
    "toy",
    "errata",
    "equation_index",
    "bibliography",
    "reproducing",
]
NOTEBOOKS = sorted(p.stem for p in (ROOT / "book").glob("*.ipynb"))
#: Pages the build executes: the notebooks and the MyST text notebooks (``file_format: mystnb``).
EXECUTED = sorted(
    NOTEBOOKS
    + [
        p.stem
        for p in (ROOT / "book").glob("*.md")
        if p.read_text(encoding="utf-8").startswith("---\nfile_format: mystnb")
    ]
)

_BUILT = (HTML / "book" / "intro.html").exists()
if not _BUILT and os.environ.get("TWOPORT_REQUIRE_BOOK") == "1":
    raise RuntimeError("TWOPORT_REQUIRE_BOOK=1 but the book is not built in _build/html")
pytestmark = [
    pytest.mark.built_book,
    pytest.mark.skipif(not _BUILT, reason="book not built: run `make book` first"),
]


@functools.lru_cache(maxsize=1)
def _pages():
    """``{page: html}`` of the built chapters, read once for the whole module (the tests only read
    it)."""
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
        assert len(ids.get(f"fig-paper-{n}", [])) == 1, (
            f"fig-paper-{n}: {ids.get(f'fig-paper-{n}')}"
        )


def test_equation_index_links_every_equation_and_figure():
    text = _pages()["equation_index"]
    for n in range(1, 22):
        assert re.search(rf'href="[a-z_]+\.html#eq-{n}"', text), f"index does not link eq-{n}"
    for n in range(1, 7):
        assert re.search(rf'href="[a-z_]+\.html#fig-paper-{n}"', text), (
            f"index does not link fig-paper-{n}"
        )


def test_no_error_output_in_pages():
    for name, text in _pages().items():
        assert "Traceback (most recent call last)" not in text, name
        assert 'class="output traceback' not in text, name


def test_figures_are_png_not_svg():
    images = list((HTML / "_images").glob("*"))
    assert images, "no images in the build"
    assert not [p for p in images if p.suffix == ".svg"], "SVG images found"


def test_reproducing_page_has_the_execution_table():
    """One row per notebook, each executed without error, with a run time."""
    text = _pages()["reproducing"]
    rows = re.findall(
        r'<tr class="row-(?:odd|even)"><td><p><a [^>]*>'
        r'<span class="doc">book/(\w+)</span></a></p></td>\s*'
        r"<td><p>[^<]*</p></td>\s*<td><p>(\w+)</p></td>\s*<td><p>([0-9.]+)</p></td>\s*<td><p>([^<]*)</p></td>",
        text,
    )
    assert sorted(r[0] for r in rows) == EXECUTED
    assert all(
        r[1] in ("cache", "force", "auto") and float(r[2]) > 0 and r[3] == "\u2705" for r in rows
    ), rows
    assert re.search(r"all \d+ pins of requirements.txt match the installed versions", text)


def test_launch_buttons_and_install_cells_only_with_a_published_address():
    """With ``repository: url:`` set, every notebook page's Binder and Colab buttons point at
    that repository's notebook; while it is empty (not published), no page has a launch button
    or shows an install cell (book/_ext/launch.py; tests/test_launch.py builds both ways)."""
    import yaml
    from bs4 import BeautifulSoup

    repo = yaml.safe_load((ROOT / "_config.yml").read_text())["repository"]["url"] or ""
    pages = _pages()
    if repo:
        slug = repo.removeprefix("https://github.com/")
        for name in NOTEBOOKS:
            text = pages[name]
            assert (
                f'href="https://mybinder.org/v2/gh/{slug}/main?urlpath=tree/book/{name}.ipynb"'
                in text
            ), name
            assert (
                f'href="https://colab.research.google.com/github/{slug}/blob/main/book/{name}.ipynb"'
                in text
            ), name
        return
    bad = []
    for name, text in pages.items():
        if "mybinder.org" in text or "colab.research.google.com" in text:
            bad.append(f"{name}: a launch button")
        soup = BeautifulSoup(text, "html.parser")
        for pre in soup.select("div.cell_input pre"):
            if re.search(r"^\s*[%!]\s*pip\s+install\b", pre.get_text(), re.MULTILINE):
                bad.append(f"{name}: an install cell")
    assert not bad, bad


_ASSET = re.compile(
    r'<(script|link|img|iframe|source|embed|object|video|audio)\b[^>]*?\b(src|href|data|srcset)="([^"]*)"',
    re.IGNORECASE,
)
_EXTERNAL = re.compile(r"^(?:[a-z][a-z0-9+.-]*:)?//", re.IGNORECASE)


def test_no_page_loads_an_asset_from_outside_the_book():
    """Every <script>/<link>/<img>/... of every page points inside _build/html (static check).

    The browser test watches the requests a page makes; this reads the tags,
    including ones a browser would only follow later.  ``<a>`` links (the
    launch buttons, the references) are not assets and may point outside.
    """
    bad = []
    for page in HTML.rglob("*.html"):
        for tag, attr, url in _ASSET.findall(page.read_text(encoding="utf-8")):
            if _EXTERNAL.match(url) or url.lower().startswith(("http:", "https:")):
                bad.append(f"{page.relative_to(HTML)}: <{tag} {attr}={url}>")
    for css in (HTML / "_static").rglob("*.css"):
        for url in re.findall(
            r"url\(\s*['\"]?((?:https?:)?//[^'\")]+)",
            css.read_text(encoding="utf-8", errors="replace"),
        ):
            bad.append(f"{css.relative_to(HTML)}: url({url})")
    assert not bad, "\n".join(bad)


def test_mathjax_is_served_by_the_book():
    for name, text in _pages().items():
        if 'class="math' in text:
            assert re.search(
                r'<script[^>]*src="(\.\./)?_static/mathjax/tex-chtml\.js(\?v=\w+)?"', text
            ), name
    assert (HTML / "_static" / "mathjax" / "tex-chtml.js").is_file()
    assert any((HTML / "_static" / "mathjax" / "output" / "chtml" / "fonts").rglob("*.woff*"))


def test_each_cell_prints_one_block_per_stream():
    """A cell that prints row by row shows one output block, not one per flush
    (nb_merge_streams)."""
    from bs4 import BeautifulSoup

    bad = []
    for name, text in _pages().items():
        for i, out in enumerate(BeautifulSoup(text, "html.parser").select("div.cell_output")):
            streams = out.select("div.output.stream")
            if len(streams) > 1:
                bad.append(f"{name}: output {i} has {len(streams)} stream blocks")
    assert not bad, "\n".join(bad)


def test_every_page_with_its_images_is_under_2_MB():
    """What a reader downloads for one page (the HTML and the images it shows; the theme's shared
    assets and
    MathJax are cached across pages) stays under 2 MB: the toy's animation included."""
    sizes = {}
    for page in (HTML / "book").glob("*.html"):
        text = page.read_text(encoding="utf-8")
        images = {
            src
            for src in re.findall(r'<img[^>]*\bsrc="([^"]+)"', text)
            if not src.startswith("data:")
        }
        sizes[page.stem] = page.stat().st_size + sum(
            (page.parent / src).resolve().stat().st_size for src in images
        )
    assert "toy" in sizes
    too_big = {name: f"{size / 1e6:.2f} MB" for name, size in sizes.items() if size >= 2e6}
    assert not too_big, too_big


def test_library_names_in_the_prose_link_to_the_api_page():
    """Every public name written as ``tp.NAME`` in a chapter's text is a link to its API entry
    (book/_ext/api_links.py); tests/test_api_page.py holds the page to an anchor per name."""
    import twoport as tp

    public = set(tp.__all__)
    unlinked = []
    for page, html in _pages().items():
        code = r"(<a [^>]*>)?<code[^>]*>(?:<span class=\"pre\">)?tp\.(\w+)"
        for m in re.finditer(code, html):
            if m.group(2) in public and not m.group(1):
                unlinked.append(f"{page}: tp.{m.group(2)}")
    assert not unlinked, unlinked


def test_the_toy_page_shows_the_notebook_widget_cell_but_loads_no_widget_javascript():
    """The chapter's notebook-toy cell (skip-execution) is shown as code without output, and no
    page carries widget state or loads a widget manager, require.js or any script from outside
    (myst-nb would add the manager from a CDN for a page with widget state)."""
    from bs4 import BeautifulSoup

    pages = _pages()
    soup = BeautifulSoup(pages["toy"], "html.parser")
    cells = [c for c in soup.select("div.cell") if "toy.notebook_toy()" in c.get_text()]
    assert len(cells) == 1, "the toy page shows no (or more than one) toy.notebook_toy() cell"
    assert cells[0].select("div.cell_output") == [], "the notebook-toy cell has an output"
    assert soup.find(id="in-a-running-notebook") is not None
    bad = []
    for name, text in pages.items():
        low = text.lower()
        for needle in (
            "application/vnd.jupyter.widget-state+json",
            "application/vnd.jupyter.widget-view+json",
            "@jupyter-widgets/html-manager",
            "require.js",
            "requirejs",
        ):
            if needle in low:
                bad.append(f"{name}: {needle}")
        for tag in BeautifulSoup(text, "html.parser").find_all("script", src=True):
            if re.match(r"^(?:[a-z][a-z0-9+.-]*:)?//", tag["src"], re.IGNORECASE):
                bad.append(f"{name}: <script src={tag['src']}>")
    assert not bad, "\n".join(bad)
