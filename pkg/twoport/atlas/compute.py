"""One cell and one chunk of the atlas: the true loop's worst case, from
:func:`twoport.sampled.worst_termination`.

A chunk is a pure function of ``(spec, index)``: no state, no randomness, no
file access, so that any worker (a process of a local cluster, a machine of
a remote one, or the caller itself) computes the same numbers, and the
driver alone writes them to the store.
"""

from __future__ import annotations

import numpy as np

from ..sampled import (
    AdmittanceInterface,
    ImpedanceInterface,
    worst_termination,
)
from ..sampled.terminations import ENV_KINDS
from .grid import AtlasSpec

__all__ = ["FIELDS", "ENV_KINDS", "interface", "cell", "compute_chunk"]

#: The arrays of an atlas, one value per cell: the least stable termination found and its
#: margin (see :class:`twoport.sampled.WorstCase`).  ``env`` is an index into ``ENV_KINDS``;
#: ``K_e``, ``B_e`` are 0 and ``m_e`` is inf where the environment kind has no such parameter.
FIELDS = ("zeta", "radius", "rate", "m_h", "b_h", "k_h", "env", "K_e", "B_e", "m_e")


def interface(spec: AtlasSpec, p: dict):
    """The sampled interface of the cell with parameters ``p`` (from :meth:`AtlasSpec.cell`)."""
    dev = spec.device_model()
    m, b = (None, None) if dev is not None else (p["m"], p["b"])
    if spec.display == "impedance":
        return ImpedanceInterface(m, b, p["T"], p["k_c"], p["b_c"], spec.sensing, device=dev)
    return AdmittanceInterface(m, b, p["T"], p["K_p"], p["K_i"], p["m_c"], p["b_c"], device=dev)


def cell(spec: AtlasSpec, flat: int) -> tuple:
    """The values of :data:`FIELDS` for the cell ``flat`` (C-order index) of ``spec``."""
    p = spec.cell(flat)
    w = worst_termination(interface(spec, p), p["family"], p["delay"], spec.model)
    h, e = w.human, w.env
    return (
        w.zeta,
        w.radius,
        w.rate,
        h.m_h,
        h.b_h,
        h.k_h,
        ENV_KINDS.index(e.kind),
        e.K_e,
        e.B_e,
        e.m_e,
    )


def compute_chunk(spec: AtlasSpec, index: int) -> dict:
    """The arrays of :data:`FIELDS` over the cells of chunk ``index``
    (``spec.chunk_cells(index)``): ``{name: 1-d array}``, ``env`` as int8, the rest float64."""
    rows = [cell(spec, i) for i in spec.chunk_cells(index)]
    cols = list(zip(*rows))
    return {
        name: np.array(col, dtype=np.int8 if name == "env" else np.float64)
        for name, col in zip(FIELDS, cols)
    }
