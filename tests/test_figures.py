"""Tests of twoport.figures: the committed PNGs, determinism, parameter checks,
and the plotted data against independent closed forms.

The committed files in figures/ are the reference: regenerating them must
give the same images, exactly (the same bytes, or else the same decoded pixels:
a 4x4 patch fails, as a test below shows).  After
an intended change of a figure, regenerate with ``make figures`` and commit.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from matplotlib.figure import Figure  # noqa: E402

import twoport as tp  # noqa: E402
from twoport import figures  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
COMMITTED = REPO / "figures"
EXPECTED_NAMES = [
    "fig1_haptic_simulation.png",
    "fig2_benchmark_device.png",
    "fig3_impedance_interface.png",
    "fig4_spring_damper_coupling.png",
    "fig5_admittance_interface.png",
    "fig6_mass_damper_coupling.png",
    "bound12.png",
    "bound21.png",
    "zwidth.png",
    "zoh_comparison.png",
]
IMP = tp.defaults.IMPEDANCE
ADM = tp.defaults.ADMITTANCE


#: The toy chapter's files, which the CLI writes after the ten (twoport.toy.figure_files).
TOY_NAMES = ["toy_push.gif", "toy_window.png"]
OLD = 1_000_000_000  # an mtime in 2001: any rewrite moves it to now


@pytest.fixture(scope="module")
def generated(figure_render):
    """Every figure rendered once per run (tests/conftest.py, shared with
    tests/test_toy_figures.py), by ``python -m twoport figures --out DIR`` in a process of its
    own, over a copy of the committed files whose mtimes are set to 2001 (OLD) and one of which,
    ``EXPECTED_NAMES[3]``, is stale (other bytes).

    Returns ``(DIR, the process, the stale file)``.
    """
    out, p, stale = figure_render
    assert stale == out / EXPECTED_NAMES[3]
    return out, p, stale


def _written(generated):
    """The files the CLI says it wrote, from its one line of strict JSON ``{"written": [...]}``."""
    import json

    _, p, _ = generated
    assert p.returncode == 0 and p.stderr == "", p.stderr
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 1, p.stdout
    result = json.loads(lines[0], parse_constant=lambda c: pytest.fail(f"JSON constant {c}"))
    assert set(result) == {"written"}
    return [Path(w) for w in result["written"]]


def _line(fig, gid, axis=None):
    axes = fig.axes if axis is None else [fig.axes[axis]]
    found = [ln for ax in axes for ln in ax.get_lines() if ln.get_gid() == gid]
    assert len(found) == 1, f"expected one line with gid {gid!r}, found {len(found)}"
    x, y = found[0].get_data()
    return np.asarray(x, dtype=float), np.asarray(y, dtype=float)


# ------------------------------------------------------------ files written


def test_write_all_writes_exactly_the_ten_files_then_the_toys(generated):
    """The CLI lists ``write_all``'s ten files in order, then the toy chapter's two, all in DIR;
    each a PNG (the toy's animation a GIF) of a plausible size, without a Software chunk."""
    out = generated[0]
    written = _written(generated)
    assert [w.name for w in written] == EXPECTED_NAMES + TOY_NAMES
    assert all(w.parent == out for w in written)
    assert sorted(q.name for q in out.iterdir()) == sorted(EXPECTED_NAMES + TOY_NAMES)
    for p in written[:10]:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", p
        assert 5_000 < len(data) < 300_000, (p, len(data))
        assert b"Software" not in data, f"{p} carries a Software metadata chunk"
    assert written[-2].read_bytes()[:6] == b"GIF89a"
    assert written[-1].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _image_difference(expected: Path, actual: Path):
    """None when the two PNGs are the same image, else why not.

    Same image: the same bytes, or the same decoded RGBA pixels.

    Exact: the figures are byte-reproducible, so any tolerance would only let
    a visible change through (an RMS tolerance of 1.0 passed a 4x4 red patch).
    Pixels are compared when the bytes differ, so that another zlib's
    compression of the same image still passes.
    """
    if expected.read_bytes() == actual.read_bytes():
        return None
    from PIL import Image

    a = np.asarray(Image.open(expected).convert("RGBA"))
    b = np.asarray(Image.open(actual).convert("RGBA"))
    if a.shape != b.shape:
        return f"{actual.name}: size {b.shape[1]}x{b.shape[0]}, expected {a.shape[1]}x{a.shape[0]}"
    n = int(np.count_nonzero(np.any(a != b, axis=-1)))
    return None if n == 0 else f"{actual.name}: {n} pixels differ from {expected}"


@pytest.mark.parametrize("name", EXPECTED_NAMES)
def test_regression_against_committed_png(generated, name):
    out = generated[0]
    _written(generated)
    expected = COMMITTED / name
    if not expected.exists():
        pytest.fail(f"{expected} is missing: run `make figures` and commit the result")
    diff = _image_difference(expected, out / name)
    assert diff is None, diff


def test_regression_catches_a_4x4_patch(tmp_path):
    """The comparison fails for a 4x4 red patch in a copy of bound12.png (issue 12).

    It passes for a re-encoding of the same pixels.
    """
    from PIL import Image

    img = Image.open(COMMITTED / "bound12.png").convert("RGBA")
    img.save(tmp_path / "recoded.png", compress_level=1)  # same pixels, other bytes
    assert (tmp_path / "recoded.png").read_bytes() != (COMMITTED / "bound12.png").read_bytes()
    assert _image_difference(COMMITTED / "bound12.png", tmp_path / "recoded.png") is None
    x, y = img.width // 2, img.height // 2
    for i in range(4):
        for j in range(4):
            img.putpixel((x + i, y + j), (255, 0, 0, 255))
    img.save(tmp_path / "patched.png")
    diff = _image_difference(COMMITTED / "bound12.png", tmp_path / "patched.png")
    assert diff is not None and diff.startswith("patched.png: ") and " pixels differ" in diff


def test_the_cli_rewrites_only_changed_files_with_identical_bytes(generated):
    """Over the copy of the committed files, the render in a process of its own gives the
    committed bytes (determinism across processes and machines: the committed files were made
    by another run), so a file whose bytes would not change keeps its mtime (Sphinx then does
    not re-read the pages that show it); the stale file, with other bytes, is rewritten."""
    _, _, stale = generated
    for w in _written(generated):
        assert w.read_bytes() == (COMMITTED / w.name).read_bytes(), w.name
        if w == stale:
            assert w.stat().st_mtime > OLD
        else:
            assert w.stat().st_mtime == OLD, w


def test_style_is_restored_after_building():
    before = dict(matplotlib.rcParams)
    fig = figures.zoh_comparison_plot(IMP["T"])
    assert isinstance(fig, Figure)
    after = dict(matplotlib.rcParams)
    assert {k for k in before if before[k] != after[k]} == set()


def test_figure_functions_return_figures_of_fixed_size():
    for build in (figures.fig1_haptic_simulation, figures.fig4_spring_damper_coupling):
        f1, f2 = build(), build()
        assert isinstance(f1, Figure)
        assert tuple(f1.get_size_inches()) == tuple(f2.get_size_inches())
        assert f1.dpi == figures.DPI


# --------------------------------------------------------- bad parameters

BAD = [
    (figures.bound12_plot, (-0.1, 1.0, 1e-3), {}, r"^m must be in \(0, inf\)"),
    (figures.bound12_plot, (0.1, math.nan, 1e-3), {}, r"^b must be in \[0, inf\) N s/m, got NaN"),
    (figures.bound12_plot, (0.1, 1.0, 0.0), {}, r"^T must be in \(0, inf\)"),
    (figures.bound12_plot, (0.1, 0.0, 1e-3), {}, r"b = 0"),
    (figures.bound12_plot, (0.1, 1.0, 1e-3), {"n": 1}, r"^n must be an integer >= 2"),
    (figures.bound21_plot, (0.1, 1.0, 1e-3, -20.0, 500.0), {}, r"^K_p must be in \[0, inf\)"),
    (figures.bound21_plot, (0.1, 1.0, 1e-3, 20.0, math.inf), {}, r"^K_i must be in \[0, inf\)"),
    (
        figures.bound21_plot,
        (0.1, 1.0, 1e-3, 20.0, 500.0),
        {"m_c_example": -1.0},
        r"^m_c must be in \(0, inf\]",
    ),
    (figures.bound21_plot, (0.1, 1.0, 1e-3, 0.0, 5000.0), {}, r"PI velocity loop is unstable"),
    (figures.zwidth_plot, (0.0, 1.0, 1e-3, 20.0, 500.0), {}, r"^m must be in \(0, inf\)"),
    (figures.zwidth_plot, (0.1, 1.0, -1e-3, 20.0, 500.0), {}, r"^T must be in \(0, inf\)"),
    (figures.zwidth_plot, (0.1, 1.0, 1e-3, 20.0, "x"), {}, r"^K_i must be a real number"),
    (figures.zoh_comparison_plot, (0.0,), {}, r"^T must be in \(0, inf\)"),
    (figures.zoh_comparison_plot, (math.inf,), {}, r"^T must be in \(0, inf\)"),
    (figures.zoh_comparison_plot, (True,), {}, r"^T must be a real number"),
]


@pytest.mark.parametrize(
    "func, args, kwargs, match", BAD, ids=[f"{f.__name__}-{i}" for i, (f, *_rest) in enumerate(BAD)]
)
def test_plot_functions_reject_bad_parameters(func, args, kwargs, match):
    with pytest.raises(ValueError, match=match):
        func(*args, **kwargs)


# ----------------------------------------- plotted data, independent forms


def test_bound12_plot_data():
    m, b, T = IMP["m"], IMP["b"], IMP["T"]
    fig = figures.bound12_plot(m, b, T)
    f, rhs = _line(fig, "bound_12")
    x = math.pi * f * T  # = w T / 2
    # (12) for the benchmark: angle ZOH = -x, |ZOH| = cos x, Re Z_dI = b.
    np.testing.assert_allclose(rhs, (1.0 - np.cos(x)) * np.cos(x) / (2.0 * b), rtol=1e-9)
    assert f[-1] < 0.5 / T and f[0] > 0

    _, g_stiff = _line(fig, "conductance_stiff")
    _, g_soft = _line(fig, "conductance_soft")
    ratio_stiff, ratio_soft = g_stiff / rhs, g_soft / rhs
    # the stiffest coupling touches the bound (grid of 1200 points) and never crosses it
    assert ratio_stiff.min() >= 1.0 - 1e-9
    assert ratio_stiff.min() <= 1.0 + 1e-4
    assert ratio_soft.min() > 1.01
    # the plotted ratio panel is the same quotient
    np.testing.assert_allclose(_line(fig, "ratio_stiff")[1], ratio_stiff, rtol=1e-12)
    # the worst-frequency marker sits where the stiffest coupling is tightest, on the bound,
    # at cos(w T/2) = (sqrt(17) - 1)/4
    (fx,), (fy,) = _line(fig, "worst_frequency")
    u_star = (math.sqrt(17.0) - 1.0) / 4.0
    assert fx == pytest.approx(math.acos(u_star) / (math.pi * T), rel=1e-9)
    assert abs(math.log(fx / f[np.argmin(ratio_stiff)])) < 0.02
    assert fy == pytest.approx(
        (1 - math.cos(math.pi * fx * T)) * math.cos(math.pi * fx * T) / (2 * b), rel=1e-9
    )
    # a stiffer spring gives less "give" at low frequency: Re(1/Z_cI) ~ (b_c - k_c T/2) (w/k_c)^2
    assert g_stiff[0] < g_soft[0]


def test_bound12_plot_draws_the_b_c_4b_design_and_a_violating_spring():
    """The two couplings of the impedance chapter's plot: the largest k_c with b_c = 4b is
    tight only as w -> 0 (its ratio to the bound falls towards 1 at the low end and stays
    above 1), and 1.2 times the stiffest k_c with its b_c falls below the bound."""
    m, b, T = IMP["m"], IMP["b"], IMP["T"]
    fig = figures.bound12_plot(m, b, T)
    f, rhs = _line(fig, "bound_12")
    x = math.pi * f * T
    z = np.exp(2j * x)

    def conductance(k_c, b_c):  # Re(1/Z_cI), (8): damper b_c plus the sampled spring k_c T/(z - 1)
        return (1 / (b_c + k_c * T / (z - 1))).real

    # b_c = 4b: (12) at w -> 0 reads (b_c - k_c T/2)/k_c^2 >= T^2/(16 b), tight at
    # k_c = 4 (sqrt 5 - 1) b/T
    _, g4 = _line(fig, "conductance_b_c_4b")
    np.testing.assert_allclose(g4, conductance(4 * (math.sqrt(5) - 1) * b / T, 4 * b), rtol=1e-9)
    _, r4 = _line(fig, "ratio_b_c_4b")
    np.testing.assert_allclose(r4, g4 / rhs, rtol=1e-12)
    assert r4.min() >= 1.0 - 1e-9 and r4[0] == pytest.approx(1.0, abs=1e-3)
    _, g12 = _line(fig, "conductance_too_stiff")
    u = (math.sqrt(17.0) - 1.0) / 4.0  # the stiffest coupling in closed form (as below)
    alpha = 1 / (u * (1 - u))
    kappa = math.sqrt(alpha * (1 + u) / u**3)
    np.testing.assert_allclose(
        g12, conductance(1.2 * 2 * kappa * b / T, (alpha + kappa) * b), rtol=1e-9
    )
    _, r12 = _line(fig, "ratio_too_stiff")
    np.testing.assert_allclose(r12, g12 / rhs, rtol=1e-12)
    assert r12.min() < 0.9


def _bound21_direct(w, m, b, T, K_p, K_i):
    """(21) from the definitions (14), (15) with K_PI = K_p + K_i T/(z-1), direct formulas."""
    z = np.exp(1j * w * T)
    zoh = (z + 1) / (2 * z)
    Zd = m * (2 / T) * (z - 1) / (z + 1) + b
    K = K_p + K_i * T / (z - 1)
    Tz = zoh * K / (Zd + zoh * K)
    ZdA = Zd + K * zoh
    return (np.abs(Tz) - Tz.real) / (2 * (1 / ZdA).real)


def test_bound21_plot_data():
    m, b, T, K_p, K_i = ADM["m"], ADM["b"], ADM["T"], ADM["K_p"], ADM["K_i"]
    m_c = 10.0
    fig = figures.bound21_plot(m, b, T, K_p, K_i, m_c_example=m_c)
    f, rhs = _line(fig, "bound_21")
    w = 2 * math.pi * f
    mid = (f > 1.0) & (f < 0.4 / T)  # away from the cancellations at both ends
    np.testing.assert_allclose(rhs[mid], _bound21_direct(w[mid], m, b, T, K_p, K_i), rtol=1e-7)

    dc = b * b / (4 * (b + K_p - K_i * T))
    nyq = 2 * m * (K_p - K_i * T / 2) / (b * T)
    (_,), (dc_y,) = _line(fig, "dc_limit")
    (nyq_x,), (nyq_y,) = _line(fig, "nyquist_limit")
    assert dc_y == pytest.approx(dc, rel=1e-12)
    assert nyq_y == pytest.approx(nyq, rel=1e-12)
    assert nyq_x == pytest.approx(0.5 / T)
    # the curve tends to both limits at the ends of the grid
    assert rhs[0] == pytest.approx(dc, rel=1e-3)
    assert rhs[-1] == pytest.approx(nyq, rel=1e-3)

    # the pure damper is a constant at the bound's supremum (the Nyquist limit), above the bound
    _, re_zc = _line(fig, "re_Z_cA")
    np.testing.assert_allclose(re_zc, nyq, rtol=1e-9)
    assert np.all(re_zc >= rhs * (1 - 1e-9))
    # a finite mass with the same b_c: Re of 1/(1/b_c + T/(m_c (z - 1))) drops below the bound near
    # DC
    _, re_m = _line(fig, "re_Z_cA_m_c_10")
    zm1 = np.expm1(1j * w * T)  # z - 1 without cancellation (the grid reaches 1e-6 pi/T)
    np.testing.assert_allclose(re_m, (1 / (1 / nyq + T / (m_c * zm1))).real, rtol=1e-6)
    assert re_m[0] < rhs[0]


def test_bound21_plot_draws_each_finite_mass_below_the_bound_near_dc():
    """The default figure (the one in figures/) draws m_c = 10, 100 and 1000 kg, as the
    admittance chapter's plot did; each is below the bound at the lowest frequency and above it
    somewhere (a heavier mass merely moves the violation to lower frequencies)."""
    m, b, T, K_p, K_i = ADM["m"], ADM["b"], ADM["T"], ADM["K_p"], ADM["K_i"]
    fig = figures.bound21_plot(m, b, T, K_p, K_i)
    f, rhs = _line(fig, "bound_21")
    zm1 = np.expm1(2j * math.pi * f * T)  # z - 1 without cancellation at low frequency
    b_c = 2 * m * (K_p - K_i * T / 2) / (b * T)  # the Nyquist limit, the pure damper's b_c
    crossings = []
    for m_c in (10.0, 100.0, 1000.0):
        _, re_m = _line(fig, f"re_Z_cA_m_c_{m_c:g}")
        np.testing.assert_allclose(re_m, (1 / (1 / b_c + T / (m_c * zm1))).real, rtol=1e-6)
        below = re_m < rhs
        assert below[0] and not below.all()
        crossings.append(f[np.argmin(below)])
    assert crossings[0] > crossings[1] > crossings[2]
    assert figures.bound21_plot(m, b, T, K_p, K_i, m_c_example=None).axes[0].get_lines()
    with pytest.raises(ValueError, match=r"^m_c must be in \(0, inf\]"):
        figures.bound21_plot(m, b, T, K_p, K_i, m_c_example=(10.0, -1.0))


def test_zwidth_plot_data():
    m, b, T, K_p, K_i = ADM["m"], ADM["b"], ADM["T"], ADM["K_p"], ADM["K_i"]
    fig = figures.zwidth_plot(m, b, T, K_p, K_i)
    assert len(fig.axes) == 2
    f, zf = _line(fig, "Z_free", axis=0)
    _, zr = _line(fig, "Z_rigid", axis=0)
    w = 2 * math.pi * f
    z = np.exp(1j * w * T)
    zoh = (z + 1) / (2 * z)
    # free environment: the operator feels the device, b + j (2m/T) tan(wT/2)
    np.testing.assert_allclose(zf, np.abs(b + 1j * (2 * m / T) * np.tan(w * T / 2)), rtol=1e-9)
    # rigid environment: the coupling spring-damper is clamped: Z_dI + ZOH Z_cI with the stiffest
    # coupling
    u = (math.sqrt(17.0) - 1.0) / 4.0
    alpha = 1 / (u * (1 - u))
    kappa = math.sqrt(alpha * (1 + u) / u**3)
    k_c, b_c = 2 * kappa * b / T, (alpha + kappa) * b
    Zd = b + 1j * (2 * m / T) * np.tan(w * T / 2)
    ok = f < 0.45 / T
    np.testing.assert_allclose(zr[ok], np.abs(Zd + zoh * (b_c + k_c * T / (z - 1)))[ok], rtol=1e-6)

    fa, zfa = _line(fig, "Z_free", axis=1)
    _, zra = _line(fig, "Z_rigid", axis=1)
    np.testing.assert_array_equal(fa, f)
    K = K_p + K_i * T / (z - 1)
    ZdA = Zd + K * zoh
    Tz = zoh * K / ZdA
    bc_a = 2 * m * (K_p - K_i * T / 2) / (b * T)
    np.testing.assert_allclose(zra[ok], np.abs(ZdA)[ok], rtol=1e-6)
    np.testing.assert_allclose(zfa[ok], np.abs(1 / (1 / ZdA + Tz / bc_a))[ok], rtol=1e-6)


def test_zoh_comparison_plot_data():
    T = 2e-3
    fig = figures.zoh_comparison_plot(T)
    f, mag5 = _line(fig, "zoh5_magnitude")
    _, magx = _line(fig, "zoh_exact_magnitude")
    _, ph5 = _line(fig, "zoh5_phase")
    _, phx = _line(fig, "zoh_exact_phase")
    x = math.pi * f * T
    assert 0 < f[0] and f[-1] < 0.5 / T
    np.testing.assert_allclose(mag5, np.cos(x), rtol=1e-9)
    np.testing.assert_allclose(magx, np.sin(x) / x, rtol=1e-9)
    np.testing.assert_allclose(ph5, -np.degrees(x), rtol=1e-9)
    np.testing.assert_allclose(phx, -np.degrees(x), rtol=1e-9)


# ------------------------------------------------ readable at the column width


def _builders():
    from twoport.figures.output import _all_figures

    return _all_figures()


@pytest.mark.parametrize("name, build", _builders(), ids=[n for n, _ in _builders()])
def test_figure_fits_the_column_with_readable_text(name, build):
    """Drawn at most COLUMN_PX wide (the book's column at 1280 px: shown at its natural size),
    every text at least MIN_TEXT_PX on screen (points x DPI/72), and nothing cut at the edge.

    Walks every Text artist of the Figure (for the schematics, the Figure schemdraw draws on):
    titles, axis and tick labels, legends, annotations, schematic labels.
    """
    from twoport.figures.style import COLUMN_PX, MIN_TEXT_PX, style, text_sizes_px

    with style():
        fig = build()
        width, height = fig.get_size_inches() * fig.dpi
        assert fig.dpi == figures.DPI
        assert round(width) <= COLUMN_PX, f"{name}: {width:.0f} px wide > {COLUMN_PX}"
        sizes = text_sizes_px(fig)
        assert len(sizes) >= 5, f"{name}: only {len(sizes)} texts"
        small = [(round(s, 1), t) for s, t in sizes if s < MIN_TEXT_PX - 1e-9]
        assert not small, f"{name}: text below {MIN_TEXT_PX} px: {small}"
        # everything drawn lies inside the canvas (a label cut at the edge is lost)
        tight = fig.get_tightbbox(fig.canvas.get_renderer())
        x0, y0, x1, y1 = (v * fig.dpi for v in tight.extents)
        assert x0 >= -1 and y0 >= -1 and x1 <= width + 1 and y1 <= height + 1, (
            name,
            (x0, y0, x1, y1),
        )


def test_committed_pngs_fit_the_column():
    """The files the chapters show are no wider than the column (so shown at 100 %)."""
    from PIL import Image

    from twoport.figures.style import COLUMN_PX

    for name in EXPECTED_NAMES:
        with Image.open(COMMITTED / name) as img:
            assert img.width <= COLUMN_PX, (name, img.size)


def test_text_sizes_px_sees_a_too_small_label():
    """The size check bites: a 9 pt label at 100 dpi is 12.5 px, reported as such."""
    from twoport.figures.style import MIN_TEXT_PX, plot_figure, style, text_sizes_px

    with style():
        fig = plot_figure(height_px=200)
        ax = fig.add_subplot()
        ax.set_xlabel("tiny", fontsize=9.0)
        sizes = dict((t, s) for s, t in text_sizes_px(fig))
    assert sizes["tiny"] == pytest.approx(9.0 * figures.DPI / 72.0)
    assert sizes["tiny"] < MIN_TEXT_PX
    with pytest.raises(ValueError, match=r"^width_px must be in \(0, 660\]"):
        plot_figure(height_px=200, width_px=661)
