"""Figure files: every figure rendered with the default parameters, written only when its bytes
change."""

from __future__ import annotations

import io
from pathlib import Path

from .. import defaults
from ..atlas import load_atlas
from .atlas_map import ATLAS_FILE, ATLAS_PNG, atlas_plot
from .plots import bound12_plot, bound21_plot, zoh_comparison_plot, zwidth_plot
from .schematics import (
    fig1_haptic_simulation,
    fig2_benchmark_device,
    fig3_impedance_interface,
    fig4_spring_damper_coupling,
    fig5_admittance_interface,
    fig6_mass_damper_coupling,
)
from .style import DPI, style

__all__ = ["FILENAMES", "write_if_changed", "write_all"]

#: File written by :func:`write_all` for each figure function, in order.
FILENAMES = {
    "fig1_haptic_simulation": "fig1_haptic_simulation.png",
    "fig2_benchmark_device": "fig2_benchmark_device.png",
    "fig3_impedance_interface": "fig3_impedance_interface.png",
    "fig4_spring_damper_coupling": "fig4_spring_damper_coupling.png",
    "fig5_admittance_interface": "fig5_admittance_interface.png",
    "fig6_mass_damper_coupling": "fig6_mass_damper_coupling.png",
    "bound12_plot": "bound12.png",
    "bound21_plot": "bound21.png",
    "zwidth_plot": "zwidth.png",
    "zoh_comparison_plot": "zoh_comparison.png",
}


def write_if_changed(path, data: bytes) -> bool:
    """Write ``data`` to ``path`` unless the file already holds exactly these bytes.

    An unchanged file keeps its modification time: Sphinx re-reads every page
    whose images are newer than its last read, so rewriting identical
    figures would turn a no-change rebuild of the book into a partial one.
    Returns whether the file was written.

    Parameters
    ----------
    path : str or path-like
        The file.
    data : bytes
        Its new contents.

    Returns
    -------
    bool
        True if the file was written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from twoport.figures import write_if_changed
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = Path(d) / "a.png"
    ...     print(write_if_changed(p, b"x"), write_if_changed(p, b"x"), write_if_changed(p, b"y"))
    True False True
    """
    path = Path(path)
    if path.is_file() and path.read_bytes() == data:
        return False
    path.write_bytes(data)
    return True


def _all_figures():
    """(file name, builder) of every figure, with the parameters of :mod:`twoport.defaults`."""
    imp = defaults.IMPEDANCE
    adm = defaults.ADMITTANCE
    return [
        (FILENAMES["fig1_haptic_simulation"], fig1_haptic_simulation),
        (FILENAMES["fig2_benchmark_device"], fig2_benchmark_device),
        (FILENAMES["fig3_impedance_interface"], fig3_impedance_interface),
        (FILENAMES["fig4_spring_damper_coupling"], fig4_spring_damper_coupling),
        (FILENAMES["fig5_admittance_interface"], fig5_admittance_interface),
        (FILENAMES["fig6_mass_damper_coupling"], fig6_mass_damper_coupling),
        (FILENAMES["bound12_plot"], lambda: bound12_plot(imp["m"], imp["b"], imp["T"])),
        (
            FILENAMES["bound21_plot"],
            lambda: bound21_plot(adm["m"], adm["b"], adm["T"], adm["K_p"], adm["K_i"]),
        ),
        (
            FILENAMES["zwidth_plot"],
            lambda: zwidth_plot(adm["m"], adm["b"], adm["T"], adm["K_p"], adm["K_i"]),
        ),
        (FILENAMES["zoh_comparison_plot"], lambda: zoh_comparison_plot(imp["T"])),
    ]


def write_all(out_dir) -> list[Path]:
    """Render every figure with the default parameters and save it as PNG in ``out_dir``.

    Parameters
    ----------
    out_dir : str or path-like
        Directory to write into (created if missing).

    Returns
    -------
    list of pathlib.Path
        The ten files, in the order of :data:`FILENAMES`; then the atlas figure
        :data:`~twoport.figures.atlas_map.ATLAS_PNG` when ``out_dir`` holds the
        stored atlas :data:`~twoport.figures.atlas_map.ATLAS_FILE`.

    Notes
    -----
    A file whose bytes would not change is left untouched
    (:func:`write_if_changed`).  The output is deterministic: same library,
    same bytes.  The atlas figure is drawn from the atlas stored beside it
    (computing one takes minutes: ``make atlas``), so ``--out figures``
    redraws it and a fresh directory gets the ten figures only.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    figures = _all_figures()
    if (out / ATLAS_FILE).is_file():
        figures.append((ATLAS_PNG, lambda: atlas_plot(load_atlas(out / ATLAS_FILE))))
    for name, build in figures:
        with style():
            fig = build()
            buffer = io.BytesIO()
            fig.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None})
        fig.clf()
        path = out / name
        write_if_changed(path, buffer.getvalue())
        paths.append(path)
    return paths
