"""The one fixed matplotlib style of every figure, so the same figure renders to the same bytes on
every run."""

from __future__ import annotations

import contextlib
import functools
import math

import matplotlib
import matplotlib.style
import numpy as np
from matplotlib.figure import Figure

__all__ = ["DPI", "style"]

#: Resolution of every figure (dots per inch), on screen and in the PNG files.
DPI = 150


_RC = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "font.size": 10.0,
    "axes.titlesize": 11.0,
    "axes.labelsize": 10.0,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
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
    "axes.prop_cycle": matplotlib.cycler(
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


# ============================================================ schematic parts


def hz(w):
    """Angular frequency (rad/s) in Hz."""
    return np.asarray(w, dtype=float) / (2.0 * math.pi)


def plot_figure(size=(7.0, 4.2)):
    """A new Figure of ``size`` inches at :data:`DPI`, not registered with pyplot."""
    fig = Figure(figsize=size, dpi=DPI)
    return fig
