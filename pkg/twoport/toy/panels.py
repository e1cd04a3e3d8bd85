"""The window's panels (pygame drawing only; the numbers come from the engine and the library).

The scene (the room at :data:`SCALE` pixels per metre) takes the window's
top-left; the panels sit around it (:data:`LAYOUT`):

``strip``
    penetration, actuator force and the energy meter over the last
    :data:`HISTORY_FRAMES` frames.  Each frame simulates about 17 periods;
    the chart draws each frame as the band from the smallest to the largest
    sample of its periods (an envelope), so a 162 Hz buzz shows as a wide
    band, not as an aliased 18 Hz wobble;
``fx``
    force against penetration over the last second of contact: its slope is
    the rendered stiffness, drawn beside the coupling's static line (``k_c``,
    or ``K_i`` for the admittance display, in series with a penalty wall);
``inset``
    the contact at :data:`ZOOM` times the scene's scale: the wall face, the
    proxy's rim, the device's rim (the proxy's disc at the device) and the
    band the device's rim swept during the frame, with a scale bar;
``map``
    :class:`twoport.toy.coupling_map.CouplingMap`: the true loop's stable
    and unstable couplings for the current grip and wall, the bound's
    region, Colgate and Schenkel's limit, the bound's design point and the
    operating point; a click there sets the coupling (:func:`map_coupling_at`).

The force arrow is drawn in the scene, ``ARROW_PX_PER_N`` pixels per newton.

What does not change from frame to frame is drawn once and blitted after:
the text through :class:`CachedFont`, the map's grid and lines while the
map stays (:func:`draw_map`'s cache), the inset's walls while its focus
stays (:func:`draw_inset`'s cache), the scene's walls
(:mod:`twoport.toy.window`).  A blit of a kept surface gives the pixels
drawing it again would, so the screenshots do not depend on it; with every
panel on a frame costs a few milliseconds of the 16.7 ms a 60 fps frame
has (``benchmarks/bench_toy.py``).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .scene import PROXY_RADIUS, WALLS

__all__ = [
    "SIZE",
    "SCENE",
    "LAYOUT",
    "SCALE",
    "ZOOM",
    "HISTORY_FRAMES",
    "ARROW_PX_PER_N",
    "PANELS",
    "COLOURS",
    "CachedFont",
    "History",
    "draw_strip",
    "draw_fx",
    "draw_inset",
    "draw_map",
    "draw_arrow",
    "draw_text",
    "map_coupling_at",
]

#: Window size (pixels): the scene (960 x 640) and the panels around it.
SIZE = (1280, 800)
#: The scene's rectangle (x, y, w, h).
SCENE = (0, 0, 960, 640)
#: Each panel's rectangle (x, y, w, h).
LAYOUT = {
    "inset": (960, 0, 320, 240),
    "fx": (960, 240, 320, 200),
    "map": (960, 440, 320, 320),
    "strip": (0, 640, 960, 120),
}
#: The panels a key toggles, in the order of the keys 1-6 (all on by default).
PANELS = ("strip", "fx", "inset", "map", "arrow", "band")
#: Pixels per metre in the scene.
SCALE = 4000.0
#: The inset's magnification over the scene.
ZOOM = 30.0
#: Frames the strip chart shows (4 s at 60 fps).
HISTORY_FRAMES = 240
#: Force arrow length per newton (pixels).
ARROW_PX_PER_N = 10.0
_FX_PERIODS = 1000  # periods of contact the force-penetration plot keeps
#: The window's colours (RGB), by what they draw: one table for the scene and the panels.
COLOURS = {
    "background": (250, 250, 250),  # behind the scene
    "ink": (20, 20, 20),  # text, axes, the operating point
    "grid": (215, 215, 215),  # grid lines, panel borders
    "panel": (255, 255, 255),  # behind a panel
    "wall": (165, 165, 175),  # the walls, in the scene and the inset
    "device": (30, 100, 220),  # the device; its penetration in the strip chart
    "band": (150, 185, 245),  # where the device went during the frame
    "proxy": (240, 140, 20),  # the proxy
    "hand": (20, 150, 60),  # the hand and the grip
    "force": (220, 40, 40),  # the coupling, the actuator force, the arrow
    "energy_in": (40, 170, 60),  # the energy meter
    "stable": (226, 240, 252),  # couplings the true loop holds (map)
    "unstable": (252, 212, 212),  # couplings it does not (map)
    "bound": (40, 160, 70),  # the bound's region, its design point, the k_c line
    "colgate": (140, 60, 170),  # Colgate and Schenkel's limit (map)
}


class History:
    """What the panels need from past frames: a ring of per-frame envelopes and recent contacts.

    :meth:`add` takes one frame's periods: penetration (m), force magnitude
    (N), energy meter (J), each an array over the periods, and the
    contact flags.  ``env`` holds, per frame, the min and max of each.
    """

    def __init__(self, frames: int = HISTORY_FRAMES):
        self.frames = frames
        self.env = np.full((frames, 6), np.nan)  # pen min/max, F min/max, E min/max
        self.n = 0
        self.fx = np.zeros((0, 2))  # (penetration, |F|) of the latest contact periods

    def add(self, pen, F, E, contact):
        row = (pen.min(), pen.max(), F.min(), F.max(), E.min(), E.max())
        self.env[self.n % self.frames] = row
        self.n += 1
        c = contact & (pen > 0)
        if np.any(c):
            self.fx = np.concatenate([self.fx, np.stack([pen[c], F[c]], axis=1)])[-_FX_PERIODS:]

    def ordered(self):
        """The envelopes oldest first (rows of nan before the window has filled)."""
        k = self.n % self.frames
        return np.concatenate([self.env[k:], self.env[:k]]) if self.n >= self.frames else self.env


class CachedFont:
    """A :class:`pygame.font.Font` whose renders are kept, by text and colour, between frames.

    Most of the window's text is the same from one frame to the next (titles,
    axis labels, help lines, the parameters); rendering a line costs more than
    blitting it, so :meth:`render` renders each ``(text, antialias, colour)``
    once.  The surfaces are the font's own, so the pixels are the same.  At
    ``most`` entries the cache starts afresh (text that changes every frame,
    such as the clock, would otherwise grow it without bound).
    """

    def __init__(self, font, most: int = 512):
        self.font = font  # the pygame font that renders
        self.most = most  # entries kept at most
        self._kept: dict[tuple, object] = {}  # key -> the rendered pygame surface

    def render(self, text, antialias, colour):
        """:meth:`pygame.font.Font.render`, rendered once per ``(text, antialias, colour)``."""
        key = (text, antialias, colour)
        surface = self._kept.get(key)
        if surface is None:
            if len(self._kept) >= self.most:
                self._kept.clear()
            surface = self._kept[key] = self.font.render(text, antialias, colour)
        return surface


def draw_text(screen, font, text, pos, colour=COLOURS["ink"]):
    """One line of antialiased ``text`` at ``pos`` (pixels), through ``font.render``: a
    :class:`CachedFont` renders each line once."""
    screen.blit(font.render(text, True, colour), pos)


def _frame(screen, pygame, rect, title, font):
    pygame.draw.rect(screen, COLOURS["panel"], rect)
    pygame.draw.rect(screen, COLOURS["grid"], rect, 1)
    draw_text(screen, font, title, (rect[0] + 6, rect[1] + 3))


def _nice(x):
    """The 1-2-5 number at or above ``x`` (> 0)."""
    e = 10.0 ** math.floor(math.log10(x))
    return next(f * e for f in (1.0, 2.0, 5.0, 10.0) if f * e >= x * (1 - 1e-12))


def draw_strip(screen, pygame, font, hist: History, F_max: float):
    """The strip chart: three rows (penetration, |F_d|, energy), one column per frame."""
    rect = LAYOUT["strip"]
    _frame(screen, pygame, rect, "", font)
    x0, y0, w, h = rect
    env = hist.ordered()
    rows = [
        ("penetration", env[:, 0:2] * 1e3, "mm", COLOURS["device"], True),
        ("|F_d|", env[:, 2:4], "N", COLOURS["force"], False),
        ("energy into the controller", env[:, 4:6] * 1e3, "mJ", COLOURS["energy_in"], True),
    ]
    rh = h // 3
    left = 150
    dx = (w - left - 8) / hist.frames
    for r, (name, data, unit, colour, auto) in enumerate(rows):
        top = y0 + r * rh + 3
        bot = top + rh - 6
        ks = np.flatnonzero(np.isfinite(data[:, 0]))  # the frames drawn so far
        good = data[ks]
        if name == "|F_d|":
            lo, hi = 0.0, F_max * 1.05
        else:
            span = _nice(max(np.abs(good).max() if good.size else 0.0, 1e-3))
            lo, hi = (-span, span) if (good.size and good.min() < 0) else (0.0, span)
        label = f"{name}: {lo:+.3g}..{hi:.3g} {unit}" if auto else f"{name}: 0..{hi:.3g} {unit}"
        draw_text(screen, font, label, (x0 + 4, top))
        if good.size:
            last = good[-1]
            draw_text(screen, font, f"now {last[0]:.3g}..{last[1]:.3g}", (x0 + 4, top + 15), colour)

        def y(val):
            return bot - (np.clip(val, lo, hi) - lo) / (hi - lo) * (bot - top)

        pygame.draw.line(screen, COLOURS["grid"], (x0 + left, y(0.0)), (x0 + w - 8, y(0.0)), 1)
        if name == "|F_d|":
            yl = y(F_max)
            pygame.draw.line(screen, COLOURS["grid"], (x0 + left, yl), (x0 + w - 8, yl), 1)
        # the envelope as one polygon: the maxima left to right, the minima back (C, not a loop)
        if ks.size:
            xk = x0 + left + ks * dx
            ya = y(good[:, 0])
            yb = np.minimum(y(good[:, 1]), ya - 1)
            pts = np.concatenate([np.stack([xk, yb], 1), np.stack([xk, ya], 1)[::-1]])
            if len(pts) >= 3:
                pygame.draw.polygon(screen, colour, pts.tolist())


def draw_fx(screen, pygame, font, hist: History, k_line: float, k_name: str):
    """Force (N) against penetration (mm) of the latest contact periods, with the line ``k_line``.

    The axes fit the points and the line's value at the largest penetration;
    the measured slope (least squares through the origin) is printed.
    """
    rect = LAYOUT["fx"]
    _frame(screen, pygame, rect, "force vs penetration (slope = rendered stiffness)", font)
    x0, y0, w, h = rect
    ax, ay, aw, ah = x0 + 44, y0 + 22, w - 56, h - 50
    pygame.draw.rect(screen, COLOURS["grid"], (ax, ay, aw, ah), 1)
    pts = hist.fx
    d_max = pts[:, 0].max() if len(pts) else 0.0
    F_top = max(pts[:, 1].max() if len(pts) else 0.0, 1e-3)
    d_max = max(d_max, F_top / k_line if k_line > 0 else 0.0, 1e-6)
    d_span, F_span = _nice(d_max), _nice(F_top)

    def px(d, F):
        return ax + d / d_span * aw, ay + ah - F / F_span * ah

    draw_text(screen, font, f"{F_span:.3g} N", (x0 + 2, ay))
    draw_text(screen, font, f"{d_span * 1e3:.3g} mm", (ax + aw - 48, ay + ah + 2))
    if k_line > 0:
        d_end = min(d_span, F_span / k_line)
        pygame.draw.line(screen, COLOURS["bound"], px(0.0, 0.0), px(d_end, k_line * d_end), 2)
    if len(pts) >= 2:
        xy = np.stack(px(pts[:, 0], pts[:, 1]), axis=1)
        pygame.draw.lines(screen, COLOURS["force"], False, xy.tolist(), 1)
    slope = float(pts[:, 0] @ pts[:, 1] / (pts[:, 0] @ pts[:, 0])) if len(pts) >= 2 else math.nan
    text = f"{k_name} line {k_line:.4g} N/m | measured {slope:.4g} N/m"
    draw_text(screen, font, text, (x0 + 6, y0 + h - 16))


def _clip_polygon(poly, x0, y0, x1, y1):
    """Sutherland-Hodgman: the part of a polygon inside the box (pixels stay small for pygame)."""
    for axis, bound, keep_above in ((0, x0, True), (0, x1, False), (1, y0, True), (1, y1, False)):
        out = []
        for i, p in enumerate(poly):
            q = poly[i - 1]
            pin = (p[axis] >= bound) == keep_above
            qin = (q[axis] >= bound) == keep_above
            if pin != qin:
                t = (bound - q[axis]) / (p[axis] - q[axis])
                out.append((q[0] + t * (p[0] - q[0]), q[1] + t * (p[1] - q[1])))
            if pin:
                out.append(p)
        poly = out
        if not poly:
            break
    return poly


@functools.lru_cache(maxsize=64)
def _arc(a0, half_angle, k):
    """Cosines and sines of ``k`` angles about ``a0`` (rad), ``half_angle`` each side (math's)."""
    a = a0 + np.linspace(-half_angle, half_angle, k)
    return np.array([math.cos(t) for t in a]), np.array([math.sin(t) for t in a])


def _rim(centre, n, to_px, half_angle=0.5, k=48):
    """Points of the disc of radius PROXY_RADIUS at ``centre`` facing ``n``, in inset pixels.

    ``to_px`` maps arrays of x and y (m) to pixels; the arc's directions are
    kept per normal (:func:`_arc`).
    """
    c, s = _arc(math.atan2(n[1], n[0]), half_angle, k)
    x, y = to_px(centre[0] + PROXY_RADIUS * c, centre[1] + PROXY_RADIUS * s)
    return np.stack([x, y], axis=1).tolist()


def draw_inset(
    screen, pygame, font, focus, normal, proxy, device, dev_lo, dev_hi, band=True, cache=None
):
    """The contact at ZOOM x: ``focus`` (m) at the centre, ``normal`` the unit vector into the wall.

    ``proxy``/``device``: the centres (m); ``dev_lo``/``dev_hi``: the device's
    extreme positions along ``normal`` over the frame (m, as points), drawn as
    a band when ``band``.  ``cache`` (a dict) keeps the panel with its walls
    while ``focus`` stays (in a steady contact it does); returns the cache.
    """
    rect = LAYOUT["inset"]
    x0, y0, w, h = rect
    scale = SCALE * ZOOM
    cx, cy = x0 + w / 2, y0 + h / 2 + 8

    def to_px(x, y):
        return cx + (x - focus[0]) * scale, cy - (y - focus[1]) * scale

    clip = screen.get_clip()
    key = (float(focus[0]), float(focus[1]))
    cache = {} if cache is None else cache
    if cache.get("focus") == key:
        screen.blit(cache["walls"], rect[:2])
    else:
        _frame(screen, pygame, rect, "", font)
        screen.set_clip(rect)
        for verts in WALLS.values():
            poly = _clip_polygon([to_px(x, y) for x, y in verts], x0, y0, x0 + w, y0 + h)
            if len(poly) >= 3:
                pygame.draw.polygon(screen, COLOURS["wall"], poly)
        screen.set_clip(clip)
        cache = {"focus": key, "walls": screen.subsurface(rect).copy()}
    screen.set_clip(rect)
    if band:
        lo, hi = _rim(dev_lo, normal, to_px), _rim(dev_hi, normal, to_px)
        pygame.draw.polygon(screen, COLOURS["band"], lo + hi[::-1])
    pygame.draw.lines(screen, COLOURS["proxy"], False, _rim(proxy, normal, to_px), 3)
    pygame.draw.lines(screen, COLOURS["device"], False, _rim(device, normal, to_px), 2)
    screen.set_clip(clip)
    bar_m = _nice(60.0 / scale)
    bar = bar_m * scale
    pygame.draw.line(
        screen, COLOURS["ink"], (x0 + 10, y0 + h - 12), (x0 + 10 + bar, y0 + h - 12), 3
    )
    draw_text(screen, font, f"{bar_m * 1e3:g} mm", (x0 + 16 + bar, y0 + h - 20))
    title = f"contact x{ZOOM:g}: proxy rim (orange), device rim (blue)"
    draw_text(screen, font, title, (x0 + 6, y0 + 3))
    return cache


def draw_arrow(screen, pygame, start, F, px_per_n=ARROW_PX_PER_N, colour=COLOURS["force"]):
    """The force ``F`` (N, pymunk axes) as an arrow from ``start`` (pixels), to scale."""
    fx, fy = F[0] * px_per_n, -F[1] * px_per_n
    L = math.hypot(fx, fy)
    if L < 1.0:
        return
    end = (start[0] + fx, start[1] + fy)
    pygame.draw.line(screen, colour, start, end, 3)
    ux, uy = fx / L, fy / L
    head = [
        end,
        (end[0] - 9 * ux + 5 * uy, end[1] - 9 * uy - 5 * ux),
        (end[0] - 9 * ux - 5 * uy, end[1] - 9 * uy + 5 * ux),
    ]
    pygame.draw.polygon(screen, colour, head)


def _map_axes():
    x0, y0, w, h = LAYOUT["map"]
    return x0 + 44, y0 + 22, w - 56, h - 70


def _frac(grid, v):
    """Where value(s) ``v`` fall on the map's axis through ``grid`` (0..1, cell centres at the grid
    points; ``inf`` is the last cell, the pure damper of the admittance map)."""
    finite = grid[np.isfinite(grid)]
    m, cells = len(finite), len(grid)
    v = np.asarray(v, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (np.log(v) - math.log(finite[0])) / math.log(finite[-1] / finite[0])
    return np.where(np.isposinf(v), (cells - 0.5) / cells, (0.5 + u * (m - 1)) / cells)


def _value(grid, f):
    """The inverse of :func:`_frac` (a click on the axis)."""
    finite = grid[np.isfinite(grid)]
    m, cells = len(finite), len(grid)
    if m < cells and f >= m / cells:
        return math.inf
    u = (f * cells - 0.5) / (m - 1)
    return float(finite[0] * (finite[-1] / finite[0]) ** u)


def draw_map(screen, pygame, font, cmap, point, cache=None):
    """Draw ``cmap`` (a :class:`~twoport.toy.coupling_map.CouplingMap` or None) and ``point``.

    ``point`` is the operating coupling ``(x, b_c)``.  ``cache`` (a dict)
    keeps the rendered grid between frames.  Returns the cache.
    """
    rect = LAYOUT["map"]
    x0, y0, w, h = rect
    imp = cmap is None or cmap.display == "impedance"
    title = "(k_c, b_c): true loop, bound (12)" if imp else "(m_c, b_c): true loop, bound (21)"
    _frame(screen, pygame, rect, title, font)
    ax, ay, aw, ah = _map_axes()
    if cmap is None:
        draw_text(screen, font, "computing the true loop...", (ax + 10, ay + ah / 2))
        return cache
    cache = {} if cache is None else cache

    def X(v):
        return ax + _frac(cmap.x, v) * aw

    def Y(v):
        return ay + ah - _frac(cmap.b_c, v) * ah

    if cache.get("key") == cmap.key:
        screen.blit(cache["panel"], rect[:2])
    else:
        _draw_map_panel(screen, pygame, font, cmap, X, Y, imp)
        cache = {"key": cmap.key, "panel": screen.subsurface(rect).copy()}
    op = (float(np.clip(X(point[0]), ax, ax + aw)), float(np.clip(Y(point[1]), ay, ay + ah)))
    pygame.draw.circle(screen, COLOURS["ink"], op, 6, 2)
    pygame.draw.line(screen, COLOURS["ink"], (op[0] - 9, op[1]), (op[0] + 9, op[1]), 1)
    pygame.draw.line(screen, COLOURS["ink"], (op[0], op[1] - 9), (op[0], op[1] + 9), 1)
    return cache


def _draw_map_panel(screen, pygame, font, cmap, X, Y, imp):
    """Everything of the map but the operating point (drawn once per map, then cached)."""
    ax, ay, aw, ah = _map_axes()
    surf = pygame.Surface((aw, ah))
    nb, nx = cmap.rate.shape
    for i in range(nb):
        for j in range(nx):
            colour = COLOURS["stable"] if cmap.rate[i, j] < 0 else COLOURS["unstable"]
            xa, xb = int(j * aw / nx), int((j + 1) * aw / nx)
            ya, yb = int(ah - (i + 1) * ah / nb), int(ah - i * ah / nb)
            surf.fill(colour, (xa, ya, xb - xa + 1, yb - ya + 1))
    screen.blit(surf, (ax, ay))
    if imp:
        ok = np.isfinite(cmap.bound_hi)
        if np.any(ok):
            lo = np.maximum(cmap.bound_lo[ok], cmap.x[0])
            left = np.stack([X(lo), Y(cmap.b_c[ok])], 1)
            right = np.stack([X(cmap.bound_hi[ok]), Y(cmap.b_c[ok])], 1)
            pygame.draw.lines(
                screen, COLOURS["bound"], True, np.concatenate([left, right[::-1]]).tolist(), 2
            )
        okc = np.isfinite(cmap.colgate) & (cmap.colgate >= cmap.x[0])
        if np.count_nonzero(okc) >= 2:
            pts = np.stack([X(cmap.colgate[okc]), Y(cmap.b_c[okc])], 1)
            pygame.draw.lines(screen, COLOURS["colgate"], False, pts.tolist(), 2)
    else:
        for j in np.flatnonzero(np.isfinite(cmap.bound_lo)):
            xj = float(X(cmap.x[j]))
            yl = float(Y(cmap.bound_lo[j]))
            yh = float(Y(min(cmap.bound_hi[j], cmap.b_c[-1])))
            pygame.draw.line(screen, COLOURS["bound"], (xj, yl), (xj, yh), 4)
    bx, by = cmap.bound_point
    if math.isfinite(by):
        p = (float(X(bx)), float(Y(by)))
        pygame.draw.polygon(
            screen, COLOURS["bound"], [(p[0], p[1] - 7), (p[0] + 6, p[1] + 5), (p[0] - 6, p[1] + 5)]
        )
        label = f"bound: {by:.4g} N s/m" if not imp else f"bound: {bx:.4g} N/m"
        draw_text(screen, font, label, (min(p[0] + 6, ax + aw - 110), p[1] - 20), COLOURS["bound"])
    xs = cmap.x[np.isfinite(cmap.x)]
    xl = f"k_c {xs[0]:.3g}..{xs[-1]:.3g} N/m" if imp else f"m_c {xs[0]:.3g}..{xs[-1]:.3g} kg | inf"
    draw_text(screen, font, xl, (ax, ay + ah + 2))
    bl = f"b_c {cmap.b_c[0]:.3g}..{cmap.b_c[-1]:.3g} N s/m"
    draw_text(screen, font, bl, (ax, ay + ah + 16))
    legend = (
        "red: unstable | green: bound | purple: Colgate"
        if imp
        else ("red: unstable | green: bound (21) | o: now")
    )
    draw_text(screen, font, legend, (ax, ay + ah + 30))


def map_coupling_at(cmap, pos):
    """The coupling ``(x, b_c)`` under the window pixel ``pos`` of the map, or None outside it.

    For the admittance map the last column is ``m_c = inf`` (a pure damper).
    """
    if cmap is None:
        return None
    ax, ay, aw, ah = _map_axes()
    fx, fy = (pos[0] - ax) / aw, (ay + ah - pos[1]) / ah
    if not (0.0 <= fx <= 1.0 and 0.0 <= fy <= 1.0):
        return None
    return _value(cmap.x, fx), _value(cmap.b_c, fy)
