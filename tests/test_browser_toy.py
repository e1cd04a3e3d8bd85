"""The in-page virtual wall (book/push) in headless Chromium, offline.

* ``window.twoportToy.simulate`` (the page's JavaScript engine) equals
  :func:`twoport.toy.line_trace` computed here, in length and to 1e-9 of the
  largest value, on scenarios inside, on and past the bound (12), in free
  space, against a spring wall, with waypoints off the sample grid, with fast
  pushes that saturate the actuator (|F| <= F_max at every sample in both) and
  on half-sample durations (Python's round half to even).
* Both refuse the same inputs with the same message (values beyond the
  library's band, text, None, bad waypoints, the sample cap of 2,000,000),
  and the k_h = 1e306 call that froze the page answers within a second.
* The design map holds the library's rates (float32, no cap), marginal cells
  as marginal; clicking the bound's dot selects the bound's own coupling.
* A scripted drag (Playwright's mouse) pushes the device into the wall: the
  scene's pixels change, the coupling force appears, the verdicts of the
  bound and of the exact loop are shown and follow a click on the design map.
* At 390 px with touch the page does not overflow and a tap moves the hand.
* No console error, no page error, no request leaves the book.

Screenshots (1280 px and 390 px) go to ``_build/screenshots-toy/``.  Skipped
like tests/test_browser.py without a build or Chromium, unless
``TWOPORT_REQUIRE_BOOK=1``.
"""

from __future__ import annotations

import functools
import http.server
import math
import threading
from pathlib import Path

import numpy as np
import pytest

from _browser import CHROMIUM, CHROMIUM_ARGS, HTML, QuietHandler, skip_unless_ready

ROOT = Path(__file__).resolve().parents[1]
PAGE = "book/push.html"
SHOTS = ROOT / "_build" / "screenshots-toy"
#: The flags of tests/test_browser.py: headless, no sandbox, no traffic of Chromium's own,
#: no name resolves.


pytestmark = pytest.mark.built_book

skip_unless_ready(PAGE)


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(QuietHandler, directory=str(HTML))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    SHOTS.mkdir(parents=True, exist_ok=True)
    try:
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
            yield b, base
            b.close()
    finally:
        server.shutdown()


#: Records the font of every text drawn on a canvas (the page's text must be >= 12 px) and the
#: last texts drawn.
FONTS = """(() => { window.__fonts = new Set();
  const f = CanvasRenderingContext2D.prototype.fillText;
  window.__texts = [];
  CanvasRenderingContext2D.prototype.fillText = function (text) {
    window.__fonts.add(this.font); window.__texts.push(String(text));
    if (window.__texts.length > 400) window.__texts.shift();
    return f.apply(this, arguments); }; })();"""


def _open(browser, **context_kw):
    b, base = browser
    ctx = b.new_context(service_workers="block", **context_kw)
    ctx.add_init_script(FONTS)
    page = ctx.new_page()
    log = {"outside": [], "failed": [], "console": [], "errors": [], "status": []}
    page.on(
        "request",
        lambda r: (
            log["outside"].append(r.url)
            if not (r.url.startswith(base) or r.url.split(":", 1)[0] in ("data", "blob", "about"))
            else None
        ),
    )
    page.on("requestfailed", lambda r: log["failed"].append(f"{r.url} ({r.failure})"))
    page.on(
        "response",
        lambda r: log["status"].append(f"{r.url} -> {r.status}") if r.status >= 400 else None,
    )
    page.on(
        "console",
        lambda m: (
            log["console"].append(f"{m.text} at {m.location.get('url')}")
            if m.type == "error" and not _theme_noise(m.text)
            else None
        ),
    )
    page.on(
        "pageerror", lambda e: log["errors"].append(str(e)) if not _theme_noise(str(e)) else None
    )
    page.goto(base + PAGE, wait_until="load")
    page.wait_for_selector('#twoport-toy[data-ready="1"]', timeout=20_000)
    return ctx, page, log


#: Errors that every page of the book logs, from the theme, not from this page (book/toy too):
#: sphinx-book-theme's theme-mode check and sphinx-thebe's script declared twice.  A 404 is
#: reported by
#: its response (log["status"]) with its address, so its console line is not needed.
THEME_NOISE = (
    "Got invalid theme mode",
    "Identifier 'THEBE_JS_URL' has already been declared",
    "Failed to load resource: the server responded with a status of 404",
)


def _theme_noise(text):
    return any(text.startswith(n) for n in THEME_NOISE)


def _clean(log):
    assert not log["status"], f"HTTP errors: {log['status']}"
    assert not log["outside"], f"requests outside the book: {log['outside']}"
    assert not log["failed"], f"failed requests: {log['failed']}"
    assert not log["console"], f"console errors: {log['console']}"
    assert not log["errors"], f"page errors: {log['errors']}"


@pytest.fixture(scope="module")
def desktop(browser):
    ctx, page, log = _open(browser, viewport={"width": 1280, "height": 900})
    yield page, log
    ctx.close()


def _scenarios():
    from twoport import max_stiffness_coupling
    from twoport import sampled as sim

    m, b, T = 0.1, 1.0, 1e-3
    best = max_stiffness_coupling(m, b, T)
    K, bc = best.k_c_max, best.b_c
    firm = [sim.GRIPS["firm"].m_h, sim.GRIPS["firm"].b_h, sim.GRIPS["firm"].k_h]
    light = [sim.GRIPS["light"].m_h, sim.GRIPS["light"].b_h, sim.GRIPS["light"].k_h]
    undamped = [0.0, 0.0, sim.GRIPS["stiff"].k_h]
    push = [[0.0, -1e-3], [0.3, 5e-3], [2.0, 5e-3]]

    def sc(k_c, grip, wall, hand=push, duration=0.5, k_w=None, T_=T, b_c=bc):
        return dict(
            m=m,
            b=b,
            T=T_,
            k_c=k_c,
            b_c=b_c,
            m_h=grip[0],
            b_h=grip[1],
            k_h=grip[2],
            wall=wall,
            hand=hand,
            duration=duration,
            k_w=k_w,
        )

    fast = [[0.0, -0.01], [0.05, 0.02], [2.0, 0.02]]
    return {
        "fast push past the bound, saturated": sc(4.0 * K, undamped, 0.0, hand=fast, duration=2.0),
        "fast push, spring wall, saturated": sc(
            4.0 * K, firm, 0.0, hand=fast, duration=1.0, k_w=1e4
        ),
        "past the bound, no force limit": dict(sc(2.0 * K, undamped, 0.0), F_max=math.inf),
        "half-sample duration 0.0025 s": sc(K, firm, 0.0, duration=0.0025),
        "half-sample duration 0.0035 s": sc(K, firm, 0.0, duration=0.0035),
        "half-sample duration 2.5 T, T = 2^-10 s": sc(
            K, firm, 0.0, duration=2.5 * 2**-10, T_=2**-10
        ),
        "inside the bound": sc(0.5 * K, firm, 0.0),
        "on the bound": sc(K, firm, 0.0),
        "past the bound": sc(2.0 * K, undamped, 0.0),
        "free space": sc(K, firm, None, hand=[[0.0, 0.0], [0.2, 0.03], [0.4, -0.01]]),
        "spring wall": sc(K, light, 0.0, hand=[[0.0, -2e-3], [0.25, 0.02], [1.0, 0.02]], k_w=1e4),
        "off-grid waypoints, T = 0.7 ms": sc(
            3000.0,
            firm,
            1e-3,
            hand=[[0.00035, -0.01], [0.12345, 0.012], [0.3001, 0.004]],
            T_=7e-4,
            b_c=4.0,
        ),
    }


SCENARIOS = _scenarios()


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_js_simulate_equals_line_trace(desktop, name):
    from twoport.toy import line_trace

    page, _ = desktop
    params = SCENARIOS[name]
    py = line_trace(**params)
    js = page.evaluate("p => window.twoportToy.simulate(p)", params)
    for key in ("t", "x_device", "force", "x_proxy", "x_hand"):
        a, j = np.asarray(py[key]), np.asarray(js[key], dtype=float)
        assert a.shape == j.shape, key
        scale = max(np.max(np.abs(a)), 1e-300)
        err = np.max(np.abs(a - j)) / scale
        assert err <= 1e-9, f"{name}: {key} differs by {err:.3g} of its largest value"
    if name.startswith("half-sample"):  # k + 1/2 periods: Python's round, half to even
        half = params["duration"] / params["T"]
        assert half % 1.0 == 0.5 and len(py["t"]) == round(half) + 1
    F_max = params.get("F_max", 10.0)
    assert np.max(np.abs(js["force"])) <= F_max and np.max(np.abs(py["force"])) <= F_max
    if "saturated" in name:  # the limit did act
        assert np.sum(np.abs(np.asarray(js["force"])) == F_max) > 10
    if name == "past the bound, no force limit":  # it did grow: the scenario is the unstable one
        assert np.max(np.abs(py["force"])) > 50.0 * np.abs(py["force"][300])
    if name == "free space":
        assert np.all(py["force"] == 0)


#: simulate(p) timed: the length of the trace, or the message and the name of the error.
_CALL = """p => {
  const t0 = performance.now();
  try {
    const r = window.twoportToy.simulate(p);
    return {ok: r.t.length, ms: performance.now() - t0};
  } catch (e) { return {err: e.message, name: e.name, ms: performance.now() - t0}; }
}"""

ON = SCENARIOS["on the bound"]
FREEZE = dict(
    m=1e-3,
    b=1,
    T=1,
    k_c=4000,
    b_c=10,
    m_h=0,
    b_h=1,
    k_h=1e306,
    wall=0.01,
    duration=5,
    hand=[[0, 0]],
)
REFUSED = {
    "k_c = -1": dict(ON, k_c=-1.0),
    "k_c = 1e25": dict(ON, k_c=1e25),
    "T = 1e-25": dict(ON, T=1e-25),
    "a wall at 1e300": dict(ON, wall=1e300),
    "k_c = 1e300": dict(ON, k_c=1e300),
    "b_c = 1e300": dict(ON, b_c=1e300),
    "k_h = 1e300": dict(ON, k_h=1e300),
    "the k_h = 1e306 call that froze the page": FREEZE,
    "k_h as text": dict(ON, k_h="stiff"),
    "k_h None": dict(ON, k_h=None),
    "k_h a bool": dict(ON, k_h=True),
    "m = 0": dict(ON, m=0.0),
    "b = 1e-25": dict(ON, b=1e-25),
    "k_w = 0": dict(ON, k_w=0.0),
    "k_w without a wall": dict(ON, wall=None, k_w=1e4),
    "F_max = 0": dict(ON, F_max=0.0),
    "F_max = -10": dict(ON, F_max=-10.0),
    "F_max as text": dict(ON, F_max="10"),
    "no waypoint": dict(ON, hand=[]),
    "hand as text": dict(ON, hand="up"),
    "a waypoint not a pair": dict(ON, hand=[[0.0, 1.0, 2.0]]),
    "a waypoint with text": dict(ON, hand=[[0.0, "1"]]),
    "waypoint times not increasing": dict(ON, hand=[[0.0, 1.0], [0.0, 2.0]]),
    "half a period": dict(ON, duration=0.0005),
    "duration 1e6 s": dict(ON, duration=1e6),
    "1e40 samples": dict(ON, duration=1e20, T=1e-20),
    "2,000,001 samples": dict(ON, duration=2000.001),
    "a trace past the doubles (no force limit)": dict(
        ON,
        k_c=1e20,
        b_c=1.0,
        m_h=0.0,
        b_h=0.0,
        k_h=1e4,
        F_max=math.inf,
        hand=[[0.0, -1e-3], [0.1, 1e-3]],
        duration=1.0,
    ),
}


@pytest.mark.parametrize("name", list(REFUSED))
def test_js_refuses_what_line_trace_refuses_with_the_same_message(desktop, name):
    from twoport.toy import line_trace

    page, _ = desktop
    params = REFUSED[name]
    with pytest.raises(ValueError) as e:
        line_trace(**params)
    js = page.evaluate(_CALL, params)
    assert js.get("err") == str(e.value), js
    assert js["name"] == "RangeError"
    assert js["ms"] < 1000.0  # an answer within a second: the page never freezes


def test_the_sample_cap_is_two_million_in_both(desktop):
    """2,000,000 periods run (2,000,001 samples) in the page and in the library; one more is
    refused by both (the message above)."""
    from twoport.toy import line_trace

    page, _ = desktop
    params = dict(ON, duration=2000.0)
    assert page.evaluate(_CALL, params).get("ok") == 2_000_001
    assert len(line_trace(**params)["t"]) == 2_000_001
    assert page.evaluate("() => window.twoportToy.MAX_SAMPLES") == 2_000_000


def _scene_pixels(page):
    return page.evaluate("() => document.querySelector('#twoport-toy canvas.tp-scene').toDataURL()")


def test_a_scripted_drag_pushes_into_the_wall(desktop):
    page, log = desktop
    page.locator("#twoport-toy").scroll_into_view_if_needed()
    page.wait_for_timeout(300)
    before = _scene_pixels(page)
    box = page.locator("#twoport-toy canvas.tp-scene").bounding_box()
    data = page.evaluate("() => window.twoportToy.app.data")

    def px(x):
        v = data["view"]
        return box["x"] + 20 + (x - v[0]) / (v[1] - v[0]) * (box["width"] - 40)

    y = box["y"] + box["height"] * 0.35
    page.mouse.move(px(data["hand_start"]), y)
    page.mouse.down()
    page.mouse.move(px(0.01), y, steps=25)
    page.wait_for_timeout(1500)
    state = page.evaluate(
        "() => { const a = window.twoportToy.app; return {x: a.loop.x, u: a.loop.u, t: a.t}; }"
    )
    page.mouse.up()
    after = _scene_pixels(page)
    assert after != before, "the scene did not change"
    assert state["t"] > 0.5, state  # real time: many periods ran
    assert state["x"] > 0 and state["u"] > 0, f"not pushing the wall: {state}"
    bound = page.locator('[data-verdict="bound"]').inner_text()
    exact = page.locator('[data-verdict="exact"]').inner_text()
    assert bound.startswith("Bound (12): satisfied"), bound
    assert exact.startswith("Exact loop in contact") and "stable" in exact, exact
    _text_is_readable(page)
    page.screenshot(path=str(SHOTS / "push_1280.png"), full_page=True)
    _clean(log)


def test_clicking_the_map_chooses_the_coupling_and_the_verdicts_follow(desktop):
    page, log = desktop
    box = page.locator("#twoport-toy canvas.tp-map").bounding_box()
    # the right-hand column of the map (the stiffest coupling of the grid) at b_c = 10.5 N s/m
    g = page.evaluate("() => window.twoportToy.app.mapGeom()")
    nk = len(page.evaluate("() => window.twoportToy.app.data.kappa"))
    nb = len(page.evaluate("() => window.twoportToy.app.data.beta"))
    ib = page.evaluate("() => window.twoportToy.app.data.beta.indexOf(10.5)")
    page.mouse.click(
        box["x"] + g["x0"] + (nk - 0.5) * g["cw"], box["y"] + g["y0"] - (ib + 0.5) * g["ch"]
    )
    page.wait_for_timeout(200)
    app = page.evaluate("() => ({ik: window.twoportToy.app.ik, ib: window.twoportToy.app.ib})")
    data = page.evaluate(
        "() => { const d = window.twoportToy.app.data;"
        " return {nk: d.kappa.length, nb: d.beta.length}; }"
    )
    assert app == {"ik": data["nk"] - 1, "ib": ib} and nb == data["nb"]
    assert page.locator('[data-verdict="bound"]').inner_text().startswith("Bound (12): violated")
    # the grip decides the exact loop's verdict: a stiff damped grip is stable there, undamped not
    for grip, verdict in (("stiff", ": stable"), ("stiff undamped", ": unstable")):
        page.select_option("#twoport-toy select >> nth=0", grip)
        page.wait_for_timeout(200)
        assert verdict in page.locator('[data-verdict="exact"]').inner_text(), grip
    _clean(log)


def _text_is_readable(page):
    fonts = page.evaluate("() => [...window.__fonts]")
    sizes = [float(f.split("px")[0].split()[-1]) for f in fonts]
    assert fonts and min(sizes) >= 12.0, fonts


def test_narrow_touch_screen(browser):
    ctx, page, log = _open(
        browser,
        viewport={"width": 390, "height": 844},
        has_touch=True,
        is_mobile=True,
        device_scale_factor=2,
    )
    try:
        width = page.evaluate("() => document.documentElement.scrollWidth")
        assert width <= 392, f"the page overflows 390 px: {width}"
        toy_width = page.evaluate(
            "() => document.getElementById('twoport-toy').getBoundingClientRect().right"
        )
        assert toy_width <= 391, toy_width
        scene = page.locator("#twoport-toy canvas.tp-scene")
        scene.scroll_into_view_if_needed()
        box = scene.bounding_box()
        target0 = page.evaluate("() => window.twoportToy.app.target")
        page.touchscreen.tap(box["x"] + box["width"] * 0.8, box["y"] + box["height"] * 0.35)
        page.wait_for_timeout(500)
        target1 = page.evaluate("() => window.twoportToy.app.target")
        assert target1 > target0 + 0.01, (target0, target1)
        _text_is_readable(page)
        page.screenshot(path=str(SHOTS / "push_390.png"), full_page=True)
        _clean(log)
    finally:
        ctx.close()


def test_page_with_assets_is_under_2_MB():
    page = HTML / PAGE
    static = HTML / "_static"
    size = (
        page.stat().st_size
        + (static / "twoport_toy.js").stat().st_size
        + (static / "twoport_toy.css").stat().st_size
    )
    size += sum(
        p.stat().st_size
        for p in (HTML / "_images").glob("*")
        if p.name in page.read_text(encoding="utf-8")
    )
    assert size < 2e6, f"{size / 1e6:.2f} MB"
    assert math.isfinite(size)


def _click_map(page, kap, bet):
    """Click the design map where the coupling (k_c T/b, b_c/b) is drawn."""
    box = page.locator("#twoport-toy canvas.tp-map").bounding_box()
    x, y = page.evaluate("([k, b]) => window.twoportToy.app.mapXY(k, b)", [kap, bet])
    page.mouse.click(box["x"] + x, box["y"] + y)
    page.wait_for_timeout(150)


def _set(page, grip="firm", wall="rigid"):
    page.select_option("#twoport-toy select >> nth=0", grip)
    page.select_option("#twoport-toy select >> nth=1", wall)
    page.wait_for_timeout(100)


def test_clicking_the_bounds_dot_selects_the_bounds_coupling(desktop):
    from twoport import max_stiffness_coupling

    page, log = desktop
    _set(page)
    d = page.evaluate(
        "() => { const d = window.twoportToy.app.data; return {m: d.m, b: d.b, T: d.T}; }"
    )
    iT = page.evaluate("() => window.twoportToy.app.iT")
    T = d["T"][iT]
    best = max_stiffness_coupling(d["m"], d["b"], T)
    _click_map(page, best.k_c_max * T / d["b"], best.b_c / d["b"])
    p = page.evaluate("() => window.twoportToy.app.params()")
    assert p["k_c"] == pytest.approx(best.k_c_max, rel=1e-12)
    assert p["b_c"] == pytest.approx(best.b_c, rel=1e-12)
    assert page.locator('[data-verdict="bound"]').inner_text().startswith("Bound (12): satisfied")
    # the exact verdict is the library's for that coupling
    from twoport import sampled as sim

    rate = sim.closed_loop_poles(
        sim.ImpedanceInterface(d["m"], d["b"], T, best.k_c_max, best.b_c),
        sim.GRIPS["firm"],
        sim.Environment.rigid(),
    ).rate
    exact = page.locator('[data-verdict="exact"]').inner_text()
    assert rate < 0 and f"decays at {-rate:.1f} /s" in exact, (rate, exact)
    # a click on a grid cell leaves the bound's coupling again
    _click_map(page, 2.0, 10.0)
    assert page.evaluate("() => window.twoportToy.app.best") is False
    _clean(log)


def test_the_map_holds_the_librarys_rates_and_marginal_cells_read_marginal(desktop):
    from twoport.toy import stability_map
    from twoport import sampled as sim

    page, log = desktop
    _set(page, "firm", "spring 10 kN/m")
    d = page.evaluate(
        "() => { const a = window.twoportToy.app, d = a.data;"
        " return {m: d.m, b: d.b, T: d.T[a.iT], kappa: d.kappa, beta: d.beta, key: a.key(),"
        " rates: Array.from(a.rates[a.key()]), walls: d.walls}; }"
    )
    kappa, beta = np.array(d["kappa"]), np.array(d["beta"])
    g = sim.GRIPS["firm"]
    lib = stability_map(
        d["m"], d["b"], d["T"], kappa * d["b"] / d["T"], beta * d["b"], g.m_h, g.b_h, g.k_h, k_w=1e4
    ).ravel()
    page_rates = np.array(d["rates"])
    assert np.array_equal(page_rates == 0, lib == 0) and np.sum(lib == 0) > 0
    assert np.array_equal(np.sign(page_rates), np.sign(lib))
    np.testing.assert_allclose(page_rates, lib, rtol=1e-7, atol=0)  # float32: 7 digits, no cap
    # the fastest map of the page: beyond the old int16 cap of 3277 /s, still the library's
    top = page.evaluate(
        "() => { const a = window.twoportToy.app, d = a.data; let best = [null, -1];"
        " for (const k of Object.keys(a.rates)) { const r = Math.max(...a.rates[k]);"
        " if (r > best[1]) best = [k, r]; }"
        " const [iT, grip, wall] = best[0].split('|');"
        " return {T: d.T[+iT], grip: d.grips[grip], k_w: d.walls[wall],"
        " rates: Array.from(a.rates[best[0]])}; }"
    )
    fast = stability_map(
        d["m"],
        d["b"],
        top["T"],
        kappa * d["b"] / top["T"],
        beta * d["b"],
        *top["grip"],
        k_w=top["k_w"],
    ).ravel()
    assert np.max(fast) > 3277.0
    np.testing.assert_allclose(top["rates"], fast, rtol=1e-7, atol=0)
    # a cell on b_c = k_c T/2: the poles put a mode at z = -1 (the oracle), the page says marginal
    j = 4
    i = int(np.flatnonzero(kappa == 2 * beta[j])[0])
    poles = sim.closed_loop_poles(
        sim.ImpedanceInterface(
            d["m"], d["b"], d["T"], kappa[i] * d["b"] / d["T"], beta[j] * d["b"]
        ),
        g,
        sim.Environment.wall(1e4),
    ).poles
    assert np.min(np.abs(poles + 1.0)) < 1e-9
    _click_map(page, kappa[i], beta[j])
    assert "marginal" in page.locator('[data-verdict="exact"]').inner_text()
    _set(page)
    _clean(log)


def test_a_fast_push_past_the_bound_keeps_the_force_within_F_max(desktop):
    page, log = desktop
    _set(page, "stiff undamped")
    nk = len(page.evaluate("() => window.twoportToy.app.data.kappa"))
    page.evaluate(
        f"() => {{ const a = window.twoportToy.app; a.best = false; a.ik = {nk - 1}; a.ib = 20;"
        " a.reset(); }"
    )
    assert "unstable" in page.locator('[data-verdict="exact"]').inner_text()
    # the hand jumps 3 cm at once, to 0.5 mm inside the wall: the loop buzzes, bang-bang at +-F_max
    page.evaluate("() => { window.twoportToy.app.target = 5e-4; }")
    page.wait_for_timeout(1500)
    s = page.evaluate(
        "() => { const a = window.twoportToy.app;"
        " return {F: a.hist.map(h => Math.abs(h[2])), x: a.hist.map(h => Math.abs(h[1])),"
        " F_max: a.data.F_max}; }"
    )
    assert s["F_max"] == 10.0 and len(s["F"]) > 100
    assert max(s["F"]) <= s["F_max"] and max(s["F"]) == s["F_max"]  # saturated, never beyond
    assert max(s["x"]) < 0.1  # the device stays by the wall
    # the buzz (about 500 Hz, many samples a frame) is drawn as the band it sweeps in each frame
    env = page.evaluate("() => window.twoportToy.app.env")
    assert env[3] - env[2] > 10.0 and env[1] > env[0], env
    _set(page)
    _clean(log)


def test_a_diverged_run_resets_itself_and_says_so(desktop):
    page, log = desktop
    _set(page, "stiff undamped")
    nk = len(page.evaluate("() => window.twoportToy.app.data.kappa"))
    # no actuator limit (not a choice on the page): the unstable loop grows past 1 m
    page.evaluate(
        f"() => {{ const a = window.twoportToy.app; a.data.F_max = Infinity; a.best = false;"
        f" a.ik = {nk - 1}; a.ib = 20; a.reset(); a.target = 0.02; }}"
    )
    page.wait_for_function(
        "() => /diverged/.test(document.querySelector('#twoport-toy .tp-status').textContent)",
        timeout=15_000,
    )
    state = page.evaluate("() => ({t: window.twoportToy.app.t, x: window.twoportToy.app.loop.x})")
    assert abs(state["x"]) < 1.0 and state["t"] < 5.0, state
    page.evaluate("() => { const a = window.twoportToy.app; a.data.F_max = 10.0; a.reset(); }")
    _set(page)
    _clean(log)


def test_a_machine_that_cannot_keep_up_is_marked_slowed_down(desktop):
    page, log = desktop
    page.evaluate("() => { window.twoportToy.app.reset(); window.__texts.length = 0; }")
    page.wait_for_timeout(300)
    texts = page.evaluate("() => window.__texts.slice()")
    assert not any("slowed down" in t for t in texts)
    # one second of wall clock in which only half a second was simulated
    page.evaluate("() => { window.twoportToy.app.clock = {wall: 0.999, sim: 0.5}; }")
    page.wait_for_timeout(300)
    assert page.evaluate("() => window.twoportToy.app.speed") < 0.6
    texts = page.evaluate("() => window.__texts.slice()")
    assert any(t.startswith("slowed down: 0.5") for t in texts), texts[-20:]
    page.evaluate("() => window.twoportToy.app.reset()")
    _clean(log)
