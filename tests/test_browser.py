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
* one full-page screenshot per page is saved in ``_build/screenshots/``.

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

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM = os.environ.get("TWOPORT_CHROMIUM", "/usr/bin/chromium")
REQUIRE = os.environ.get("TWOPORT_REQUIRE_BOOK") == "1"

#: Chromium flags: headless, no sandbox (CI runs as root), and no traffic of its own.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    "--no-first-run",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]

#: How long MathJax may take to typeset one page (ms).
MATHJAX_TIMEOUT = 60_000


def _missing_reason():
    if not (HTML / "book" / "intro.html").exists():
        return "book not built: run `make book` first (or `make check-book`)"
    if not Path(CHROMIUM).exists():
        return f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:  # pragma: no cover - pinned in requirements.txt
        return "playwright is not installed"
    return None


pytestmark = pytest.mark.built_book

_REASON = _missing_reason()
if _REASON is not None:
    if REQUIRE:
        raise RuntimeError(f"TWOPORT_REQUIRE_BOOK=1 but {_REASON}")
    pytest.skip(_REASON, allow_module_level=True)

PAGES = sorted(p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
               if not p.relative_to(HTML).parts[0].startswith("_"))


_REFRESH = re.compile(r'<meta http-equiv="Refresh" content="0; url=([^"]+)"', re.IGNORECASE)


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest's output clean
        pass


# In-page script: wait for MathJax, then report what the page shows.
_INSPECT = """
async () => {
  const mj = window.MathJax;
  let mathjax = "absent";
  if (mj && mj.startup && mj.startup.promise) { await mj.startup.promise; mathjax = mj.version || "?"; }
  const maths = Array.from(document.querySelectorAll("span.math, div.math"));
  const untypeset = maths.filter(e => !e.querySelector("mjx-container")).map(e => e.textContent.slice(0, 80));
  const errors = [];
  if (mj && mj.startup && mj.startup.document) {
    for (const item of mj.startup.document.math) {
      const node = item.typesetRoot;
      const err = node && node.querySelector && node.querySelector("mjx-merror");
      if (err) errors.push((err.getAttribute("data-mjx-error") || "error") + " in: " + String(item.math).slice(0, 120));
    }
  }
  const imgs = Array.from(document.images);
  await Promise.all(imgs.map(i => i.complete ? null : new Promise(r => { i.onload = i.onerror = r; })));
  const broken = imgs.filter(i => !(i.naturalWidth > 0)).map(i => i.getAttribute("src"));
  const outputs = Array.from(document.querySelectorAll(
      ".output.traceback, .output.error, .output.stderr, .cell_output .stderr, .cell_output .traceback"))
      .map(e => e.className);
  const links = Array.from(document.querySelectorAll("a[href]")).map(a => a.href);
  const ids = Array.from(document.querySelectorAll("[id]")).map(e => e.id)
      .concat(Array.from(document.querySelectorAll("a[name]")).map(e => e.getAttribute("name")));
  return {mathjax, n_math: maths.length, n_typeset: document.querySelectorAll("mjx-container").length,
          untypeset, errors, n_img: imgs.length, broken, outputs, links, ids,
          text: document.body.innerText};
}
"""


@pytest.fixture(scope="module")
def walk():
    """Serve the build, open every page once, and return ``{page: report}``."""
    from playwright.sync_api import sync_playwright

    handler = functools.partial(_QuietHandler, directory=str(HTML))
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
                str(profile), executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
                viewport={"width": 1280, "height": 900}, service_workers="block")
            for name in PAGES:
                page = context.new_page()
                failed, outside, bad_status = [], [], []
                page.on("requestfailed", lambda r, f=failed: f.append(f"{r.url} ({r.failure})"))
                page.on("request", lambda r, o=outside: o.append(r.url)
                        if not (r.url.startswith(base) or r.url.split(":", 1)[0] in ("data", "blob", "about"))
                        else None)
                page.on("response", lambda r, s=bad_status: s.append(f"{r.url} -> {r.status}")
                        if r.status >= 400 else None)
                refresh = _REFRESH.search((HTML / name).read_text(encoding="utf-8"))
                if refresh:  # a redirect page (index.html): follow it, then inspect the target
                    target = urljoin(base + name, refresh.group(1))
                    with page.expect_navigation(url=target, wait_until="load"):
                        page.goto(base + name)
                else:
                    page.goto(base + name, wait_until="load")
                report = page.evaluate(_INSPECT)
                page.screenshot(path=str(SHOTS / (name.replace("/", "__")[:-5] + ".png")), full_page=True)
                report.update(failed=failed, outside=outside, bad_status=bad_status, url=page.url)
                reports[name] = report
                page.close()
            context.close()
    finally:
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)
    return {"base": base, "pages": reports}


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
    assert not r["untypeset"], f"{len(r['untypeset'])} of {r['n_math']} untypeset: {r['untypeset'][:5]}"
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
    shots = sorted(SHOTS.glob("*.png"))
    assert len(shots) == len(PAGES)
    assert all(p.stat().st_size > 5_000 for p in shots)  # a rendered page, not a blank
