"""The paper's figures and the book's design plots (matplotlib + schemdraw).

Figs. 1-6 of Adams & Hannaford (1998) are redrawn as block diagrams and
mechanical schematics (:mod:`schemdraw` on a matplotlib canvas); four plots
show the design procedures of the paper with numbers computed by the
library:

* :func:`fig1_haptic_simulation`: human operator -- haptic interface -- virtual environment;
* :func:`fig2_benchmark_device`: the benchmark device (3), mass ``m`` and damper ``b``;
* :func:`fig3_impedance_interface`: impedance display (7) + coupling (8);
* :func:`fig4_spring_damper_coupling`: spring ``k_c`` in parallel with damper ``b_c``;
* :func:`fig5_admittance_interface`: admittance display (16) + coupling (17);
* :func:`fig6_mass_damper_coupling`: mass ``m_c`` in series with damper ``b_c``;
* :func:`bound12_plot`: the bound (12) and four spring-damper couplings;
* :func:`bound21_plot`: the bound (21), its limits, the pure damper and three coupling masses;
* :func:`zwidth_plot`: free and rigid impedances of both interfaces;
* :func:`zoh_comparison_plot`: the hold model (5) against a true zero-order hold;
* :func:`atlas_plot`: the true loop's stable couplings (an atlas of :mod:`twoport.atlas`)
  beside the bound's region and Colgate and Schenkel's line.

Every function returns a :class:`matplotlib.figure.Figure` that is not
registered with pyplot (nothing to close, no double display in Jupyter),
:data:`COLUMN_PX` pixels wide: no wider than the book's column, so a chapter
shows it at its natural size, and every text in it is at least
:data:`MIN_TEXT_PX` pixels (titles, labels and legends :data:`TEXT_PX`, the
size of the book's body text).  Multi-panel figures stack their panels, one
per row.
All of them build their figure inside one fixed matplotlib style
(:func:`style`), and :func:`write_all` saves inside it too, without
metadata, so the PNG files are byte-for-byte reproducible.

Modules: ``style`` (the one matplotlib style, :data:`DPI`, the sizes in
pixels and the helpers a new figure module reuses: ``plot_figure``,
``legend_above``, ``pt``, :func:`text_sizes_px`), ``schematics``
(Figs. 1-6), ``plots`` (the design plots), ``atlas_map`` (the atlas figure) and
``output`` (:func:`write_all`,
:func:`write_if_changed`: a file is written only when its bytes change); which may import
which is ``ORDER`` of ``tests/test_layering.py``.
"""

from .._optional import require

require("matplotlib", "twoport.figures", "figures")  # before the modules below import it

from . import atlas_map, output, plots, schematics, style as _style  # noqa: E402
from .style import *  # noqa: E402,F401,F403
from .schematics import *  # noqa: E402,F401,F403
from .plots import *  # noqa: E402,F401,F403
from .atlas_map import *  # noqa: E402,F401,F403
from .output import *  # noqa: E402,F401,F403

__all__ = _style.__all__ + schematics.__all__ + plots.__all__ + atlas_map.__all__ + output.__all__
