"""The one fixed matplotlib style of every figure, so the same figure renders to the same bytes on
every run, and every figure is drawn at the width of the book's column, to be read there; and the
one table format (:func:`table`): math headers, formatted numbers, words for booleans, no index."""

from __future__ import annotations

import contextlib
import functools
import html
import math

import matplotlib
import matplotlib.rcsetup
import matplotlib.style
import numpy as np
from matplotlib.figure import Figure

__all__ = [
    "COLUMN_PX",
    "DPI",
    "MIN_TEXT_PX",
    "TEXT_PX",
    "TICK_PX",
    "Table",
    "legend_above",
    "plot_figure",
    "style",
    "table",
    "text_sizes_px",
]

#: Width of every figure in pixels: at most the book's content column.  Measured in headless
#: Chromium at a 1280 px viewport (sphinx-book-theme): a ``{figure}`` sits in a 672 px box, a
#: cell's output in 688 px; 660 leaves a margin.  A PNG no wider than its box is shown at its
#: natural size (100 %), so the pixel sizes below are the sizes a reader sees.
COLUMN_PX = 660

#: Resolution of every figure (dots per inch), on screen and in the PNG files.  100 dpi makes
#: matplotlib's point-sized defaults (line widths, markers, ticks) look as they do on screen;
#: the figures are sized in pixels (:func:`px`), so the number only converts points.
DPI = 100

#: Text size (pixels on screen) of titles, axis labels, legends and schematic labels: the body
#: text of the book is 16 px.
TEXT_PX = 16.0

#: Text size (pixels) of tick labels and small annotations.
TICK_PX = 15.0

#: The smallest text any figure may carry (pixels); tests/test_figures.py holds every figure to it.
MIN_TEXT_PX = 14.0


def pt(size_px: float) -> float:
    """A size in pixels on screen (at :data:`DPI`) as matplotlib points.

    Parameters
    ----------
    size_px : float
        A size (pixels).

    Returns
    -------
    float
        The size (points, 1/72 inch).

    Examples
    --------
    >>> from twoport.figures.style import pt, px
    >>> pt(20.0), px(pt(20.0))
    (14.4, 20.0)
    """
    return size_px * 72.0 / DPI


def px(size_pt: float) -> float:
    """A size in matplotlib points as pixels on screen (at :data:`DPI`).

    Parameters
    ----------
    size_pt : float
        A size (points).

    Returns
    -------
    float
        The size (pixels).

    Examples
    --------
    >>> from twoport.figures.style import px
    >>> px(7.2)
    10.0
    """
    return size_pt * DPI / 72.0


_RC = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "font.size": pt(TEXT_PX),
    "axes.titlesize": pt(TEXT_PX),
    "axes.labelsize": pt(TEXT_PX),
    "legend.fontsize": pt(TEXT_PX),
    "figure.titlesize": pt(TEXT_PX + 1.0),
    "xtick.labelsize": pt(TICK_PX),
    "ytick.labelsize": pt(TICK_PX),
    "legend.handlelength": 2.6,
    "legend.borderaxespad": 0.3,
    "legend.labelspacing": 0.35,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.6,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.facecolor": "white",
    "savefig.edgecolor": "white",
    "savefig.transparent": False,
    "savefig.bbox": None,
    "figure.facecolor": "white",
    "svg.hashsalt": "twoport-haptics",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "path.simplify": True,
    "path.simplify_threshold": 0.111111111111,
    "agg.path.chunksize": 0,
    "text.usetex": False,
    "text.hinting": "force_autohint",
    "text.antialiased": True,
    "lines.antialiased": True,
    "patch.antialiased": True,
    "axes.formatter.use_mathtext": True,
    "axes.prop_cycle": matplotlib.rcsetup.cycler(  # matplotlib.cycler, as its stubs name it
        color=["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#7f7f7f"]
    ),
}

# Colours used consistently across the plots.
C_BOUND = "black"
C_STIFF = "#1f77b4"
C_SOFT = "#2ca02c"
C_MARK = "#d62728"
C_IMP = "#1f77b4"
C_ADM = "#d62728"


@contextlib.contextmanager
def style():
    """Context manager: matplotlib's default style plus the fixed settings of these figures.

    DejaVu Sans text and math (shipped with matplotlib, so no system font
    enters), fixed dpi, a fixed SVG hash salt and path simplification, so
    the same figure renders to the same bytes on every run.

    Yields
    ------
    None
        Inside the block, ``matplotlib.rcParams`` hold the figure style;
        they are restored on exit.

    Examples
    --------
    >>> import matplotlib
    >>> from twoport.figures import style
    >>> with style():
    ...     inside = matplotlib.rcParams["svg.hashsalt"]
    >>> inside is not None
    True
    """
    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        yield


def styled(func):
    """Build the figure of ``func`` inside :func:`style` (keeps name and docstring)."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with style():
            return func(*args, **kwargs)

    return wrapper


# ============================================================ plot helpers


def hz(w):
    """Angular frequency (rad/s) in Hz."""
    return np.asarray(w, dtype=float) / (2.0 * math.pi)


def plot_figure(height_px: float, width_px: float = COLUMN_PX) -> Figure:
    """A new Figure ``width_px`` x ``height_px`` pixels at :data:`DPI`, not registered with pyplot.

    The width defaults to the column (:data:`COLUMN_PX`) and may not exceed it: a wider PNG is
    shrunk by the browser, and its text with it.  The layout is matplotlib's constrained
    layout, which also makes room for a legend outside the axes (:func:`legend_above`).

    Parameters
    ----------
    height_px : float > 0
        Height (pixels).
    width_px : float, 0 < width_px <= COLUMN_PX
        Width (pixels), default :data:`COLUMN_PX`.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If ``width_px`` is outside ``(0, COLUMN_PX]`` (the message names it).

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, plot_figure
    >>> fig = plot_figure(300)
    >>> round(fig.get_figwidth() * fig.dpi) == COLUMN_PX, round(fig.get_figheight() * fig.dpi)
    (True, 300)
    """
    if not 0 < width_px <= COLUMN_PX:
        raise ValueError(f"width_px must be in (0, {COLUMN_PX}], got {width_px!r}")
    return Figure(figsize=(width_px / DPI, height_px / DPI), dpi=DPI, layout="constrained")


def legend_above(fig, handles, labels, title=None, ncol=1, **kwargs):
    """One frameless legend for ``fig``, above its axes (``loc="outside upper left"``).

    Labels that carry parameter values are long: at the column's width and a readable size
    they would cover the curves inside the axes.  ``title`` is the figure's title, written as
    the legend's (a ``suptitle`` would overlap an outside legend).  Returns the Legend.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (from :func:`plot_figure`: constrained layout).
    handles, labels : sequence
        The artists and their labels.
    title : str, optional
        The figure's title.
    ncol : int >= 1
        Legend columns.
    **kwargs
        Passed to :meth:`matplotlib.figure.Figure.legend`.

    Returns
    -------
    matplotlib.legend.Legend

    Examples
    --------
    >>> from twoport.figures import legend_above, plot_figure
    >>> fig = plot_figure(300)
    >>> line, = fig.add_subplot().plot([0, 1], [0, 1])
    >>> legend_above(fig, [line], ["a line"], title="A title").get_title().get_text()
    'A title'
    """
    return fig.legend(
        handles,
        labels,
        loc="outside upper left",
        ncol=ncol,
        frameon=False,
        title=title,
        title_fontsize=pt(TEXT_PX + 1.0),
        alignment="left",
        **kwargs,
    )


def text_sizes_px(fig) -> list[tuple[float, str]]:
    """(size in pixels at :data:`DPI`, text) of every visible, non-empty text of ``fig``.

    Draws the figure first (tick labels exist only after a draw).  Used by the tests to hold
    every figure to :data:`MIN_TEXT_PX`; mathtext sub- and superscripts are drawn smaller
    than their text's size and are not counted.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    list of (float, str)

    Examples
    --------
    >>> from twoport.figures import MIN_TEXT_PX, fig2_benchmark_device, text_sizes_px
    >>> min(size for size, _ in text_sizes_px(fig2_benchmark_device())) >= MIN_TEXT_PX
    True
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text

    if fig.canvas is None or not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return [
        (px(t.get_fontsize()), t.get_text())
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip()
    ]


# ============================================================ tables


_MATH_CLASS = "math notranslate nohighlight"


def _math_html(text: str) -> str:
    """``text`` as HTML, each ``$...$`` span as inline math (MathJax's ``\\( \\)``, in the span
    Sphinx itself writes for inline math); everything else escaped."""
    parts = text.split("$")
    if len(parts) % 2 == 0:
        raise ValueError(f"text has an unmatched '$': {text!r}")
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            out.append(f'<span class="{_MATH_CLASS}">\\({html.escape(part)}\\)</span>')
        else:
            out.append(html.escape(part))
    return "".join(out)


class Table:
    """A formatted table (from :func:`table`): shown as HTML in a notebook or a built page and as
    aligned plain text elsewhere.

    Attributes
    ----------
    columns : list of str
        The column headers, ``$...$`` spans as math.
    cells : list of list of str
        The formatted cell texts, one list per row.
    numeric : list of bool
        Whether each column holds numbers (right-aligned).

    Examples
    --------
    >>> from twoport.figures import table
    >>> t = table([["stiffest", 9350.56]], ["coupling", "$k_c$ (N/m)"], formats=[None, ".0f"])
    >>> t.cells, t.numeric
    ([['stiffest', '9351']], [False, True])
    """

    def __init__(self, columns, cells, numeric):
        self.columns = list(columns)
        self.cells = [list(r) for r in cells]
        self.numeric = list(numeric)

    def _repr_html_(self) -> str:
        def align(j):
            return "right" if self.numeric[j] else "left"

        def row(tag, texts):
            return "<tr>" + "".join(
                f'<{tag} style="text-align:{align(j)};padding:0.15em 0.6em">{_math_html(c)}</{tag}>'
                for j, c in enumerate(texts)
            ) + "</tr>"

        head = row("th", self.columns)
        body = "".join(row("td", r) for r in self.cells)
        return (
            '<div class="tp-table" style="overflow-x:auto;max-width:100%">'
            f"<table><thead>{head}</thead><tbody>{body}</tbody></table></div>"
        )

    def __repr__(self) -> str:
        rows = [self.columns] + self.cells
        width = [max(len(r[j]) for r in rows) for j in range(len(self.columns))]
        lines = [
            "  ".join(
                c.rjust(width[j]) if self.numeric[j] else c.ljust(width[j]) for j, c in enumerate(r)
            ).rstrip()
            for r in rows
        ]
        lines.insert(1, "  ".join("-" * n for n in width))
        return "\n".join(lines)


def _cell(value, fmt, words) -> tuple[str, bool]:
    """(text, is a number) of one table cell."""
    if value is None:
        return "\u2013", False
    if isinstance(value, (bool, np.bool_)):
        return (words[0] if value else words[1]), False
    if isinstance(value, (int, float, np.integer, np.floating)):
        v = float(value)
        if math.isnan(v):
            return "\u2013", False
        if isinstance(value, (int, np.integer)) and fmt is None:
            return str(int(value)), True
        return format(v, fmt or ".4g"), True
    return str(value), False


def table(rows, columns, formats=None, words=("yes", "no")) -> Table:
    """A table of ``rows`` under ``columns``: math headers, formatted numbers, words for booleans.

    Parameters
    ----------
    rows : sequence of sequences
        One sequence of values per row, as many as ``columns``.  A bool (Python or numpy) is
        written as a word (``words``), ``None`` or NaN as a dash, another number with its
        column's format, anything else with ``str``.  There is no index column: a row's label
        is its first value.
    columns : sequence of str
        The headers; ``$...$`` spans are inline math (``"$k_{c,\\max}$ (N/m)"``).
    formats : sequence of (str or None), or dict {column index: str}, optional
        A format specification (:func:`format`) per column, e.g. ``".6g"`` or ``".1f"``;
        ``None`` (the default) writes a float with ``".4g"`` and an integer as it is.
    words : (str, str), optional
        The words written for True and for False (``("yes", "no")``).

    Returns
    -------
    Table
        Displayed as an HTML table (numbers right-aligned) by Jupyter and Jupyter Book, and as
        aligned plain text by ``repr``.

    Raises
    ------
    ValueError
        If a row's length differs from the number of columns, ``formats`` has the wrong length,
        or a text has an unmatched ``$``.

    Examples
    --------
    >>> from twoport.figures import table
    >>> t = table([["stiffest", 9350.56, True], ["1 % stiffer", 9444.07, False]],
    ...           ["coupling", "$k_c$ (N/m)", "stable"], formats=[None, ".0f", None])
    >>> print(repr(t))
    coupling     $k_c$ (N/m)  stable
    -----------  -----------  ------
    stiffest            9351  yes
    1 % stiffer         9444  no
    """
    columns = [str(c) for c in columns]
    n = len(columns)
    if isinstance(formats, dict):
        bad = [k for k in formats if not (isinstance(k, int) and 0 <= k < n)]
        if bad:
            raise ValueError(f"formats keys must be column indices in [0, {n - 1}], got {bad!r}")
        formats = [formats.get(j) for j in range(n)]
    elif formats is None:
        formats = [None] * n
    else:
        formats = list(formats)
        if len(formats) != n:
            raise ValueError(f"formats must have one entry per column ({n}), got {len(formats)}")
    cells, numeric = [], [False] * n
    seen = [False] * n
    for i, row in enumerate(rows):
        row = list(row)
        if len(row) != n:
            raise ValueError(f"rows[{i}] must have {n} values (one per column), got {len(row)}")
        texts = []
        for j, value in enumerate(row):
            text, is_number = _cell(value, formats[j], words)
            texts.append(text)
            if text != "\u2013":
                numeric[j] = (numeric[j] or not seen[j]) and is_number
                seen[j] = True
        cells.append(texts)
    for text in columns + [t for r in cells for t in r]:
        _math_html(text)  # raises on an unmatched $
    return Table(columns, cells, numeric)
