"""The built book in a real browser, offline: every page of ``_build/html``.

``make check-book`` (which ``.ci/run`` calls) builds the book and runs this
module.  The pages are served on 127.0.0.1 by a local HTTP server and opened
in headless Chromium (Debian's ``/usr/bin/chromium``, driven by Playwright
with a fresh profile) whose host resolver maps every name except 127.0.0.1 to
NOTFOUND, so a page that would reach the network fails here instead of in a
reader's offline laptop.  For every page it asserts:

* no request failed, none answered with an HTTP error, and none went to any
  address but the local server (``data:``/``blob:`` URLs are the page's own);
* every math element (``span.math``/``div.math``, as Sphinx writes them) was
  typeset by MathJax into an ``mjx-container``, and none is a TeX error
  (``mjx-merror``);
* every ``<img>`` loaded (``naturalWidth > 0``);
* no Python traceback, error or stderr output is shown;
* every internal link resolves: the target file exists and, when the link has
  a ``#fragment``, the target page has an element with that id;
* with ``TWOPORT_SCREENSHOTS=1`` (``make screenshots``), one full-page screenshot per page is
  saved in ``_build/screenshots/`` (and one at a phone's width, 390 px, in
  ``_build/screenshots/390/``), as JPEG: for a person to look at, and about twice as fast to
  encode as PNG for the long pages (of a page taller than JPEG's 65,535 px, the API page, its
  first screen).  They check nothing and cost as much as the rest of the walk, so CI's
  ``make check-book`` does not take them.

And, as a reader sees the page (issue 16):

* at 1280 px no code input, cell output, table or display equation is wider
  than its box (nothing scrolls sideways);
* at 390 px no display equation loses its left side (one that is too wide
  scrolls in its own box, starting at its left edge);
* no figure is shown below 70 % of the size it was drawn at;
* no test machinery is visible (``NBVAL``, ``assert``, lines ending ``: True``);
* every mention of an erratum (``E1`` ... ``E13``) is a link;
* no raw Markdown table text (``| --- |``) is shown as a paragraph;

and (issue 26):

* no page scrolls sideways at 390 px (the document is no wider than the window);
* no page logs a console error or throws an uncaught exception;
* no page is taller than 30,000 px at 1280 px;
* no visible text names a test file (``tests/...``, ``test_x.py``) or says "Pinned by";
* no heading is numbered twice ("7.3. 1. The impedance display");
* no plain "finding N" (a numbering that no longer exists).

The counts of each kind, per page, are written to ``_build/layout-report.json``.

The whole walk happens once (a module fixture); the tests then report each
check for each page.  Without a build, or without Chromium, the module is
skipped -- unless ``TWOPORT_REQUIRE_BOOK=1`` (set by ``.ci/run``), which
turns the skip into a failure so CI cannot pass without looking.
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import threading
from pathlib import Path
from urllib.parse import unquote, urldefrag, urljoin, urlsplit

import pytest

from _browser import CHROMIUM, CHROMIUM_ARGS, HTML, QuietHandler, skip_unless_ready

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "_build" / "screenshots"
#: Whether the walk saves its screenshots (``make screenshots``).
TAKE_SHOTS = os.environ.get("TWOPORT_SCREENSHOTS") == "1"


#: How long a page may take to load (ms).
NAVIGATION_TIMEOUT = 180_000
#: How long MathJax may take to typeset one page (ms).
MATHJAX_TIMEOUT = 60_000

#: The two widths a reader uses: a laptop and a phone (CSS px).
WIDE, NARROW = 1280, 390
#: Smallest scale at which a figure may be shown, relative to its drawn size.
MIN_FIGURE_SCALE = 0.70
#: Figures the library draws (figures/*.png); their size is fixed in pkg/twoport/figures.
LIBRARY_FIGURES = frozenset(p.name for p in (ROOT / "figures").glob("*.png"))
#: Pages whose reading layout is another issue's work: expected to fail the layout checks until
#: then.
PENDING: dict[str, str] = {}
#: Chapters with work of issue 16 still open, per check: the test reports them as xfail
#: (with what it found) until they are done; remove a page from the list when it passes.
OPEN = {
    # notebook plots drawn wider than the column (688 px), multi-panel ones side by side
    "figures": set(),
    "markers": set(),  # result cells that still print a check ("...: True") among their results
}


#: The tallest a page may be at 1280 px (CSS px): about 33 screens.
MAX_HEIGHT = 30_000

#: Pages that fail a check of issue 26 only because of their notebook, whose fix is the work of
#: the notebook branch (another helper's): reported as xfail with what was found.  When the
#: branches are merged, remove a page from its set; an empty set means the check holds
#: everywhere.  (Measured on the bookinfra branch's build.)
NOTEBOOK_BRANCH: dict[str, set[str]] = {
    "pageWide": set(),
    "testNames": set(),
    "findings": set(),
    "doubled": set(),
    "console": set(),
    "tall": set(),
}


def _notebook_branch(check, name, problems):
    if problems and name in NOTEBOOK_BRANCH.get(check, ()):
        pytest.xfail(
            f"the notebook branch fixes this page ({check}): "
            + "; ".join(str(p) for p in problems)[:2000]
        )


def _open(check, name, problems, lines):
    if problems and name in OPEN.get(check, ()):
        pytest.xfail(f"issue 16 still open here ({check}): " + "; ".join(lines)[:2000])


def _pending(name, problems):
    if problems and name in PENDING:
        pytest.xfail(f"{PENDING[name]}: {len(problems)} found")


pytestmark = pytest.mark.built_book

skip_unless_ready("book/intro.html")

PAGES = sorted(
    p.relative_to(HTML).as_posix()
    for p in HTML.rglob("*.html")
    if not p.relative_to(HTML).parts[0].startswith("_")
)


_REFRESH = re.compile(r'<meta http-equiv="Refresh" content="0; url=([^"]+)"', re.IGNORECASE)


# In-page script: what a reader sees at the current width.  Installed on every page
# (add_init_script) as window.__twoportLayout; returns lists of short descriptions.
_LAYOUT = """
window.__twoportLayout = async () => {
  const mj = window.MathJax;
  if (mj && mj.startup && mj.startup.promise) { await mj.startup.promise; }
  const article = document.querySelector("article.bd-article")
      || document.querySelector("main") || document.body;
  // Shown to a reader: not inside a closed <details> (hide-input, dropdown solutions), rendered.
  const shown = e => {
    const closed = e.closest("details:not([open])");
    if (closed && !e.closest("summary")) return false;
    if (e.checkVisibility && !e.checkVisibility()) return false;
    return e.getClientRects().length > 0;
  };
  const art = article.getBoundingClientRect();
  const snippet = e => (e.textContent || "").replace(/\\s+/g, " ").trim().slice(0, 70);
  const where = e => {
    const s = e.closest("section[id]");
    return s ? "#" + s.id : "";
  };
  const wide = [];
  const boxes = [
    ["code", "div.cell_input pre, div.highlight pre"],
    ["output", "div.cell_output pre, div.cell_output div.output, div.cell_output table"],
    ["table", "article table"],
  ];
  for (const [kind, sel] of boxes) {
    for (const e of article.querySelectorAll(sel)) {
      if (!shown(e)) continue;
      if (e.scrollWidth > e.clientWidth + 1)
        wide.push(`${kind} ${where(e)} (${e.scrollWidth} > ${e.clientWidth} px): ${snippet(e)}`);
    }
  }
  const cutLeft = [];
  for (const c of article.querySelectorAll('mjx-container[display="true"]')) {
    if (!shown(c)) continue;
    const box = c.getBoundingClientRect();
    const math = c.querySelector("mjx-math") || c;
    const r = math.getBoundingClientRect();
    const tex = (c.closest(".math") || c).getAttribute("id") || snippet(c.closest(".math") || c);
    if (c.scrollWidth > c.clientWidth + 1 || r.right > box.right + 1 || r.left < box.left - 1)
      wide.push(`equation ${where(c)} (${Math.round(r.width)} px in `
                + `${Math.round(box.width)} px): ${tex}`);
    const lim = Math.max(box.left, art.left, 0);
    if (r.left < lim - 1 && c.scrollLeft === 0)
      cutLeft.push(`equation ${where(c)} starts ${Math.round(lim - r.left)} px `
                   + `left of what can be seen: ${tex}`);
  }
  const small = [];
  for (const img of article.querySelectorAll("img")) {
    if (!shown(img) || !(img.naturalWidth > 0)) continue;
    const scale = img.getBoundingClientRect().width / img.naturalWidth;
    if (scale < __MIN_SCALE__ - 1e-3) {
      const name = (img.getAttribute("src") || "").split("/").pop();
      small.push({name, scale: Math.round(scale * 1000) / 1000, natural: img.naturalWidth,
                  shown: Math.round(img.getBoundingClientRect().width), where: where(img)});
    }
  }
  // visible text only: the text nodes a reader sees, split into lines
  const markers = [];
  const tw = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  for (let n = tw.nextNode(); n; n = tw.nextNode()) {
    const p = n.parentElement;
    if (!p || !shown(p) || p.closest("script, style, mjx-container")) continue;
    for (const l of n.textContent.split("\\n"))
      if (/NBVAL|^\\s*assert\\b|:\\s*(True|False)\\s*$/.test(l))
        markers.push(l.trim().slice(0, 90));
  }
  // erratum mentions (E1 ... E19) in prose that are not links
  const unlinked = [];
  const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    if (!p || !shown(p)
        || p.closest("a, code, pre, h1, h2, h3, h4, h5, h6, mjx-container, .math, script, style"))
      continue;
    const m = n.textContent.match(/\\bE1?\\d\\b/g);
    if (m) unlinked.push(`${m.join(", ")} ${where(p)}: ${n.textContent.trim().slice(0, 70)}`);
  }
  // what a reader must not read: a test file or "Pinned by", a plain "finding N"
  const testNames = [], findings = [];
  const tw2 = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  for (let n = tw2.nextNode(); n; n = tw2.nextNode()) {
    const p = n.parentElement;
    if (!p || !shown(p) || p.closest("script, style")) continue;
    const t = n.textContent;
    const m = t.match(/\\btests\\/\\w+\\.py|\\btest_\\w+\\.py\\b|\\bPinned by\\b/);
    if (m) testNames.push(`${where(p)}: ${t.trim().slice(0, 90)}`);
    const f = t.match(/\\bfindings? \\d+\\b/i);
    if (f) findings.push(`${where(p)}: ${t.trim().slice(0, 90)}`);
  }
  // a heading numbered twice: the book's section number, then the heading's own ("7.3. 1. ...")
  const doubled = [];
  for (const h of article.querySelectorAll("h1, h2, h3, h4, h5, h6")) {
    const num = h.querySelector(".section-number");
    if (!num) continue;
    const own = (h.textContent || "").slice(num.textContent.length);
    if (/^\\s*\\d+[.)]\\s/.test(own))
      doubled.push((h.textContent || "").replace(/\\s+/g, " ").replace(/#$/, "").trim());
  }
  // the page itself scrolls sideways: what sticks out on the right
  const doc = document.documentElement;
  const pageWide = [];
  if (doc.scrollWidth > doc.clientWidth + 1) {
    pageWide.push(`page ${doc.scrollWidth} px wide in ${doc.clientWidth} px`);
    for (const e of article.querySelectorAll("*")) {
      if (pageWide.length > 6) break;
      if (!shown(e)) continue;
      const r = e.getBoundingClientRect();
      if (r.right > doc.clientWidth + 1 && !e.closest("mjx-container, div.math"))
        pageWide.push(`${e.tagName.toLowerCase()} ${where(e)} to ${Math.round(r.right)} px: `
                      + snippet(e));
    }
  }
  const rawTables = Array.from(article.querySelectorAll("p"))
      .filter(p => shown(p) && /\\|\\s*:?(-{3,}|[\\u2013\\u2014]+):?\\s*\\|/.test(p.textContent))
      .map(snippet);
  return {wide, cutLeft, small, markers, unlinked, rawTables, testNames, findings, doubled,
          pageWide, height: doc.scrollHeight, width: window.innerWidth};
};
""".replace("__MIN_SCALE__", repr(MIN_FIGURE_SCALE))


# In-page script: wait for MathJax, then report what the page shows.
_INSPECT = """
async () => {
  const mj = window.MathJax;
  let mathjax = "absent";
  if (mj && mj.startup && mj.startup.promise) {
    await mj.startup.promise;
    mathjax = mj.version || "?";
  }
  const maths = Array.from(document.querySelectorAll("span.math, div.math"));
  const untypeset = maths.filter(e => !e.querySelector("mjx-container"))
      .map(e => e.textContent.slice(0, 80));
  const errors = [];
  if (mj && mj.startup && mj.startup.document) {
    for (const item of mj.startup.document.math) {
      const node = item.typesetRoot;
      const err = node && node.querySelector && node.querySelector("mjx-merror");
      if (err) errors.push((err.getAttribute("data-mjx-error") || "error") + " in: "
                           + String(item.math).slice(0, 120));
    }
  }
  const imgs = Array.from(document.images);
  await Promise.all(imgs.map(
      i => i.complete ? null : new Promise(r => { i.onload = i.onerror = r; })));
  const broken = imgs.filter(i => !(i.naturalWidth > 0)).map(i => i.getAttribute("src"));
  const outputs = Array.from(document.querySelectorAll(
      ".output.traceback, .output.error, .output.stderr, "
      + ".cell_output .stderr, .cell_output .traceback"))
      .map(e => e.className);
  const links = Array.from(document.querySelectorAll("a[href]")).map(a => a.href);
  const layout = await window.__twoportLayout();
  const ids = Array.from(document.querySelectorAll("[id]")).map(e => e.id)
      .concat(Array.from(document.querySelectorAll("a[name]")).map(e => e.getAttribute("name")));
  return {mathjax, n_math: maths.length,
          n_typeset: document.querySelectorAll("mjx-container").length,
          untypeset, errors, n_img: imgs.length, broken, outputs, links, ids,
          text: document.body.innerText, layout};
}
"""


def _screenshot(page, path):
    """A JPEG of the whole page, or of its first screen when the page is taller than JPEG's
    65,535 px (the API page): for a person to look at."""
    if not TAKE_SHOTS:
        return
    tall = page.evaluate("document.documentElement.scrollHeight") > 65_000
    page.screenshot(path=str(path), full_page=not tall, type="jpeg", quality=80)


@pytest.fixture(scope="module")
def walk():
    """Serve the build, open every page once, and return ``{page: report}``."""
    from playwright.sync_api import sync_playwright

    handler = functools.partial(QuietHandler, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    shutil.rmtree(SHOTS, ignore_errors=True)
    SHOTS.mkdir(parents=True)
    reports = {}
    profile = ROOT / "_build" / ".chromium-profile"
    shutil.rmtree(profile, ignore_errors=True)
    try:
        with sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(
                str(profile),
                executable_path=CHROMIUM,
                headless=True,
                args=CHROMIUM_ARGS,
                viewport={"width": WIDE, "height": 900},
                service_workers="block",
            )
            # a loaded machine (CI, or 2 cores shared by several builds) can take longer than
            # Playwright's default 30 s to load a long page with its MathJax
            context.set_default_navigation_timeout(NAVIGATION_TIMEOUT)
            context.set_default_timeout(NAVIGATION_TIMEOUT)
            context.add_init_script(_LAYOUT)
            (SHOTS / str(NARROW)).mkdir()
            for name in PAGES:
                page = context.new_page()
                failed, outside, bad_status, console = [], [], [], []
                page.on(
                    "console",
                    lambda m, c=console: c.append(m.text) if m.type == "error" else None,
                )
                page.on("pageerror", lambda e, c=console: c.append(f"uncaught: {e}"))
                page.on("requestfailed", lambda r, f=failed: f.append(f"{r.url} ({r.failure})"))
                page.on(
                    "request",
                    lambda r, o=outside: (
                        o.append(r.url)
                        if not (
                            r.url.startswith(base)
                            or r.url.split(":", 1)[0] in ("data", "blob", "about")
                        )
                        else None
                    ),
                )
                page.on(
                    "response",
                    lambda r, s=bad_status: (
                        s.append(f"{r.url} -> {r.status}") if r.status >= 400 else None
                    ),
                )
                refresh = _REFRESH.search((HTML / name).read_text(encoding="utf-8"))
                if refresh:  # a redirect page (index.html): follow it, then inspect the target
                    target = urljoin(base + name, refresh.group(1))
                    with page.expect_navigation(url=target, wait_until="load"):
                        page.goto(base + name)
                else:
                    page.goto(base + name, wait_until="load")
                report = page.evaluate(_INSPECT)
                shot = name.replace("/", "__")[:-5] + ".jpg"
                _screenshot(page, SHOTS / shot)
                page.set_viewport_size({"width": NARROW, "height": 844})
                page.wait_for_timeout(100)
                report["narrow"] = page.evaluate("window.__twoportLayout()")
                _screenshot(page, SHOTS / str(NARROW) / shot)
                report.update(
                    failed=failed,
                    outside=outside,
                    bad_status=bad_status,
                    console=console,
                    url=page.url,
                )
                reports[name] = report
                page.close()
            context.close()
    finally:
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)
    _write_layout_report(reports)
    return {"base": base, "pages": reports}


def _write_layout_report(reports):
    """Counts per page and kind (what the layout tests assert on), for people comparing builds."""
    import json

    out = {}
    for name, r in reports.items():
        lay, nar = r["layout"], r["narrow"]
        out[name] = {
            "wide_at_1280": lay["wide"],
            "cut_left_at_390": nar["cutLeft"],
            "small_figures": lay["small"],
            "test_markers": lay["markers"],
            "unlinked_errata": lay["unlinked"],
            "raw_tables": lay["rawTables"],
            "page_wide_at_390": nar["pageWide"],
            "test_names": lay["testNames"],
            "plain_findings": lay["findings"],
            "doubled_numbers": lay["doubled"],
            "console_errors": r["console"],
            "taller_than_30000_at_1280": [lay["height"]] if lay["height"] > MAX_HEIGHT else [],
        }
    totals = {k: sum(len(v[k]) for v in out.values()) for k in next(iter(out.values()), {})}
    (ROOT / "_build" / "layout-report.json").write_text(
        json.dumps({"totals": totals, "pages": out}, indent=1)
    )


def test_every_page_was_visited(walk):
    assert "book/intro.html" in walk["pages"] and len(walk["pages"]) == len(PAGES) >= 12


@pytest.mark.parametrize("name", PAGES)
def test_no_request_fails_or_leaves_the_book(walk, name):
    r = walk["pages"][name]
    assert not r["failed"], f"failed requests: {r['failed']}"
    assert not r["bad_status"], f"HTTP errors: {r['bad_status']}"
    assert not r["outside"], f"requests outside the book: {r['outside']}"


@pytest.mark.parametrize("name", PAGES)
def test_every_equation_is_typeset(walk, name):
    r = walk["pages"][name]
    if r["n_math"]:
        assert r["mathjax"] != "absent", "MathJax did not load"
        assert r["mathjax"].startswith("3."), f"MathJax {r['mathjax']}"
    assert not r["untypeset"], (
        f"{len(r['untypeset'])} of {r['n_math']} untypeset: {r['untypeset'][:5]}"
    )
    assert r["n_typeset"] >= r["n_math"]
    assert not r["errors"], f"TeX errors: {r['errors']}"


@pytest.mark.parametrize("name", PAGES)
def test_every_image_loads(walk, name):
    r = walk["pages"][name]
    assert not r["broken"], f"images not loaded: {r['broken']}"


@pytest.mark.parametrize("name", PAGES)
def test_no_traceback_or_error_output(walk, name):
    r = walk["pages"][name]
    assert "Traceback (most recent call last)" not in r["text"]
    assert not r["outputs"], f"error/stderr outputs: {r['outputs']}"


@pytest.mark.parametrize("name", PAGES)
def test_every_internal_link_resolves(walk, name):
    base = walk["base"]
    pages = walk["pages"]
    bad = []
    for href in walk["pages"][name]["links"]:
        if not href.startswith(base):
            continue  # external (launch buttons, references) or mailto: not a file of the book
        url, fragment = urldefrag(href)
        rel = unquote(urlsplit(url).path)[1:] or "index.html"
        if rel.endswith("/"):
            rel += "index.html"
        target = HTML / rel
        if not target.is_file():
            bad.append(f"{href}: no file {rel}")
        elif fragment and rel.endswith(".html"):
            if rel not in pages:
                bad.append(f"{href}: page {rel} not visited")
            elif unquote(fragment) not in pages[rel]["ids"]:
                bad.append(f"{href}: no id #{fragment} in {rel}")
    assert not bad, "\n".join(bad)


def test_one_screenshot_per_page(walk):
    if not TAKE_SHOTS:
        pytest.skip("screenshots are taken by `make screenshots` (TWOPORT_SCREENSHOTS=1)")
    shots = sorted(SHOTS.glob("*.jpg"))
    narrow = sorted((SHOTS / str(NARROW)).glob("*.jpg"))
    assert len(shots) == len(PAGES) == len(narrow)
    assert all(p.stat().st_size > 5_000 for p in shots + narrow)  # a rendered page, not a blank


# ------------------------------------------------------------------ what a reader sees


@pytest.mark.parametrize("name", PAGES)
def test_figures_shown_at_70_percent_of_their_drawn_size(walk, name):
    small = walk["pages"][name]["layout"]["small"]
    ours = [s for s in small if s["name"] not in LIBRARY_FIGURES]
    lines = [
        f"{s['name']} {s['where']}: {s['shown']} of {s['natural']} px ({s['scale']:.0%})"
        for s in small
    ]
    _pending(name, ours)
    _open("figures", name, ours, lines)
    assert not ours, f"{len(ours)} figures below {MIN_FIGURE_SCALE:.0%}:\n" + "\n".join(lines)
    if (
        small
    ):  # only figures drawn by pkg/twoport/figures (being moved into twoport.figures: issue 11)
        pytest.xfail(
            "library figures drawn wider than the column, to be redrawn at the column's width "
            "after the figures package lands: " + "; ".join(lines)
        )


#: What a reader must not see on any page, one check each: its name -> (the width's report,
#: ``"layout"`` at 1280 px or ``"narrow"`` at 390 px; its key there, a list of what was found;
#: what one of those is, for the failure message).
NOT_SEEN = {
    "nothing_wider_than_its_box_at_1280": ("layout", "wide", f"boxes scroll sideways at {WIDE} px"),
    "no_equation_cut_at_the_left_at_390": (
        "narrow",
        "cutLeft",
        f"equations lose their left side at {NARROW} px",
    ),
    "no_test_machinery_is_visible": ("layout", "markers", "visible test lines"),
    "erratum_mentions_are_links": ("layout", "unlinked", "erratum mentions without a link"),
    "no_raw_markdown_table_text": ("layout", "rawTables", "raw Markdown tables shown as text"),
    # issue 26
    "no_page_scrolls_sideways_at_390": ("narrow", "pageWide", f"page wider than {NARROW} px"),
    "no_test_file_or_pinned_by_is_visible": (
        "layout",
        "testNames",
        'visible test names or "Pinned by"',
    ),
    "no_plain_finding_n": ("layout", "findings", 'plain "finding N" (a numbering that is gone)'),
    "no_doubled_section_number": ("layout", "doubled", "headings numbered twice"),
}


@pytest.mark.parametrize("check", NOT_SEEN)
@pytest.mark.parametrize("name", PAGES)
def test_what_a_reader_must_not_see(walk, name, check):
    width, key, what = NOT_SEEN[check]
    found = walk["pages"][name][width][key]
    _pending(name, found)
    _open(key, name, found, [str(f) for f in found])
    _notebook_branch(key, name, found)
    assert not found, f"{len(found)} {what}:\n" + "\n".join(str(f) for f in found)


@pytest.mark.parametrize("name", PAGES)
def test_no_console_error(walk, name):
    """Nothing the page's scripts log as an error, nothing thrown and not caught (issue 26:
    sphinx-thebe's script included twice, book/_ext/quiet_console.py)."""
    errors = walk["pages"][name]["console"]
    _notebook_branch("console", name, errors)
    assert not errors, "\n".join(errors)


@pytest.mark.parametrize("name", PAGES)
def test_no_page_taller_than_30000_px_at_1280(walk, name):
    """A page a reader can find things in: the API reference is split per part (issue 26)."""
    height = walk["pages"][name]["layout"]["height"]
    _notebook_branch("tall", name, [height] if height > MAX_HEIGHT else [])
    assert height <= MAX_HEIGHT, f"{height} px tall at {WIDE} px"
