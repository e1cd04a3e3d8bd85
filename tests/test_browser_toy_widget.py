"""The notebook toy's front end (twoport/toy/data/widget.js) in headless Chromium, offline.

No notebook server: a tiny page imports the ES module and renders it with a
stand-in for anywidget's model whose ``send`` calls a
:class:`twoport.toy.ToySession` in this process (Playwright's exposed
function) and hands the reply back as a ``msg:custom`` event, as the comm
would.  So the whole loop runs for real: the mouse moves over the canvas,
the module sends the pointer's path, the kernel's engine advances, the canvas
draws what came back.  Checked: it draws (the scene's pixels change where the
device went), the hand follows the mouse to where the session says, a
control typed in a field reaches the session and a bad one comes back as its
message, the module fetches nothing and logs no error.  A screenshot goes to
``_build/screenshots-toy/notebook_widget.png``.

Needs Chromium and Playwright (not the built book); marked ``built_book`` with
the other browser tests, so `make check-book` runs it and `make test` does not.
"""

from __future__ import annotations

import functools
import http.server
import json
import threading
from pathlib import Path

import pytest

from _browser import CHROMIUM, CHROMIUM_ARGS, REQUIRE, QuietHandler

pytestmark = pytest.mark.built_book

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "_build" / "screenshots-toy"

_reason = None
if not Path(CHROMIUM).exists():
    _reason = f"no Chromium at {CHROMIUM}"
else:
    try:
        import playwright.sync_api  # noqa: F401
        import pymunk  # noqa: F401
    except ImportError as exc:  # pragma: no cover - pinned in requirements.txt
        _reason = str(exc)
if _reason is not None:
    if REQUIRE:
        raise RuntimeError(f"TWOPORT_REQUIRE_BOOK=1 but {_reason}")
    pytest.skip(_reason, allow_module_level=True)

from twoport import toy  # noqa: E402
from twoport.toy import widget as W  # noqa: E402

_HTML = """<!doctype html><html><body style="margin:0;width:900px">
<div id="out"></div>
<script type="module">
import widget from "./widget.js";
const handlers = [];
const model = {
  get: (key) => (key === "view" ? VIEW : undefined),
  send: (msg) => window.kernel(msg).then((reply) => {
    window.sent = (window.sent || 0) + 1;
    for (const h of handlers) h(reply, []);
  }),
  on: (event, h) => { if (event === "msg:custom") handlers.push(h); },
  off: (event, h) => { const k = handlers.indexOf(h); if (k >= 0) handlers.splice(k, 1); },
};
window.cleanup = widget.render({ model, el: document.getElementById("out") });
</script></body></html>
"""


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    folder = tmp_path_factory.mktemp("widget")
    (folder / "widget.js").write_text(W.esm_source(), encoding="utf-8")
    (folder / "index.html").write_text(
        _HTML.replace("VIEW", json.dumps(W._view())), encoding="utf-8"
    )
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(QuietHandler, directory=str(folder))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    session = toy.ToySession()
    received = []

    def kernel(msg):
        received.append(msg)
        return session.handle(msg)

    log = {"outside": [], "errors": []}
    try:
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
            ctx = b.new_context(viewport={"width": 900, "height": 820})
            p = ctx.new_page()
            p.on(
                "request",
                lambda r: log["outside"].append(r.url) if not r.url.startswith(base) else None,
            )
            # the browser asks for /favicon.ico by itself; its 404 is not the module's
            p.route("**/favicon.ico", lambda route: route.fulfill(status=204, body=""))
            p.on("console", lambda m: log["errors"].append(m.text) if m.type == "error" else None)
            p.on("pageerror", lambda e: log["errors"].append(str(e)))
            p.expose_function("kernel", kernel)
            p.goto(base + "index.html", wait_until="load")
            p.wait_for_function("window.sent > 2", timeout=20_000)
            yield p, session, received, log
            b.close()
    finally:
        server.shutdown()


def _canvas_box(p):
    return p.locator("canvas").bounding_box()


def test_the_mouse_is_the_hand_and_the_canvas_draws_what_the_engine_computed(page):
    p, session, received, log = page
    box = _canvas_box(p)
    assert box["width"] == 820 and box["height"] == 580
    scene = p.locator("canvas").screenshot()
    # move the mouse from the hand's start toward the block, in small steps
    for k in range(60):
        p.mouse.move(box["x"] + 250 + 2 * k, box["y"] + 200)
        p.wait_for_timeout(20)
    p.wait_for_timeout(600)  # the hand reaches the pointer (0.5 m/s), the frames go on
    paths = [m for m in received if m["type"] == "path"]
    assert len(paths) > 30
    samples = [q for m in paths for q in m["path"]]
    assert all(q[0] <= m["until"] for m in paths for q in m["path"])
    assert samples[-1][1:] == [368, 200]
    # the session's hand went where the pointer is: (368 - 300)/2500 m
    assert session.hand == pytest.approx((68 / 2500, 0.0), abs=1e-12)
    # simulated time is the front end's clock since its first path message (to one period and
    # what the cap dropped)
    T = session.scenario.T
    clock = paths[-1]["until"] - paths[0]["until"]
    assert abs(session.engine.t + session.dropped - clock) < 2 * T
    assert session.engine.t > 1.0
    # the module plays the periods out behind the clock by its stated latency: the period shown
    # is at most the latency old (and at most one frame more) and not from the future
    fps, latency, shown, now = p.evaluate(
        "() => { const d = document.querySelector('.twoport-toy').dataset;"
        " return [+d.fps, +d.latency, +d.shown, performance.now() / 1000]; }"
    )
    assert fps > 0 and 0 < latency < 5.0
    assert now - latency - 0.1 <= shown <= now - latency + T
    after = p.locator("canvas").screenshot()
    assert after != scene
    SHOTS.mkdir(parents=True, exist_ok=True)
    p.screenshot(path=str(SHOTS / "notebook_widget.png"), full_page=True)
    assert not log["outside"] and not log["errors"], log


def test_a_control_reaches_the_session_and_a_bad_one_comes_back_named(page):
    p, session, received, log = page
    field = p.locator("label", has_text="b_c").locator("input")
    field.fill("20")
    field.press("Enter")
    p.wait_for_timeout(300)
    assert session.scenario.b_c == 20.0
    assert {"type": "set", "name": "b_c", "value": "20"} in received
    field.fill("soft")
    field.press("Enter")
    p.wait_for_timeout(300)
    assert session.scenario.b_c == 20.0
    assert "b_c must be a number, got 'soft'" in p.locator(".twoport-toy").inner_text()
    p.locator("select").first.select_option("admittance")
    p.wait_for_timeout(400)
    assert session.scenario.display == "admittance"
    assert p.locator("label", has_text="k_c").locator("input").is_disabled()
    assert not log["outside"] and not log["errors"], log


def test_removing_the_view_stops_its_frames(page):
    p, session, received, log = page
    p.evaluate("window.cleanup()")
    p.wait_for_timeout(200)
    n = len(received)
    p.wait_for_timeout(500)
    assert len(received) == n
