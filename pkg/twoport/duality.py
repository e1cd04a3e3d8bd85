"""The duality between impedance and admittance displays (Section III.B).

The *dual* of a two-port exchanges efforts and flows at both ports:
``F -> v``, ``v -> F``.  With the paper's sign convention (port-2 flow
counted into the network) the hybrid matrix ``H`` of a network and the
alternate hybrid matrix ``G'`` of its dual are related by::

    G' = D H D,    D = diag(1, -1),    i.e.  [[h11, -h12], [-h21, h22]]

(and likewise ``Y' = D Z D``, ``Z' = D Y D``, ``H' = D G D``).  The
products ``p12 p21`` and the real parts of ``p11, p22`` are unchanged, so
Llewellyn's ``eta`` is invariant under duality.

Applied to the impedance display (7), ``[[Z_dI, ZOH], [-1, 0]]``, the dual is
``[[Z_dI, -ZOH], [1, 0]]`` as a G matrix; (16) is
``[[1/Z_dA, -T(z)], [1, 0]]``.  They coincide under the substitutions

* impedance function ``Z_dI(z)`` -> admittance function ``1/Z_dA(z)``,
* force transfer ``ZOH(z)`` -> velocity transfer ``T(z)``,

and for the couplings (9) -> (18): ``1/Z_cI`` -> ``Z_cA``, i.e.
``b_c -> 1/b_c`` and ``k_c -> 1/m_c`` (spring in parallel with damper ->
mass in series with damper), both discretised by the same rectangular rule.
"""

from __future__ import annotations


from . import _validate as v
from .immittance import TwoPort

__all__ = [
    "DUAL_FORM",
    "dual",
    "dual_matrix",
    "dual_coupling_parameters",
    "dual_substitutions",
]

#: Form of the dual network for each form of the original.
DUAL_FORM = {"z": "y", "y": "z", "h": "g", "g": "h"}


def dual_matrix(p):
    """``D P D`` with ``D = diag(1, -1)``: parameters of the dual network (form swapped by
    :data:`DUAL_FORM`).

    Parameters
    ----------
    p : array of complex, shape (2, 2, ...)
        Two-port parameters, finite.

    Returns
    -------
    ndarray of complex
        A new array, ``p`` with the off-diagonal entries negated.

    Raises
    ------
    ValueError
        If ``p`` is not a finite array of shape (2, 2, ...) (the message names ``p``).

    Examples
    --------
    >>> import numpy as np
    >>> from twoport.duality import dual_matrix
    >>> dual_matrix(np.array([[1, 2], [3, 4]], dtype=complex)).real.tolist()
    [[1.0, -2.0], [-3.0, 4.0]]
    """
    p = v.two_port("p", p).copy()
    p[0, 1] = -p[0, 1]
    p[1, 0] = -p[1, 0]
    return p


def dual(tp: TwoPort) -> TwoPort:
    """The dual two-port (efforts <-> flows): Z <-> Y, H <-> G.

    Parameters
    ----------
    tp : TwoPort
        The network.

    Returns
    -------
    TwoPort
        The dual, in the form :data:`DUAL_FORM` gives, on the same grid.

    Raises
    ------
    TypeError
        If ``tp`` is not a :class:`~twoport.immittance.TwoPort`.

    Examples
    --------
    The dual of the impedance display (7) is a G matrix with ``g21 = +1``:

    >>> import math
    >>> import twoport as tp
    >>> from twoport.duality import dual
    >>> G = dual(tp.impedance_display_hybrid([math.pi / 2e-3], 0.1, 1.0, 1e-3))
    >>> G.form, float(G.p[1, 0, 0].real)
    ('g', 1.0)
    """
    if not isinstance(tp, TwoPort):
        raise TypeError(f"tp must be a TwoPort, got {type(tp).__name__}")
    return TwoPort(dual_matrix(tp.p), DUAL_FORM[tp.form], tp.w)


def dual_coupling_parameters(k_c: float, b_c: float):
    """Mass-damper ``(m_c, b_c')`` dual to the spring-damper ``(k_c, b_c)``: ``m_c = 1/k_c``, ``b_c'
    = 1/b_c``.

    With these, ``Z_cA(z) = 1/Z_cI(z)`` at every ``z`` (same rectangular rule).

    Parameters
    ----------
    k_c : float > 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).

    Returns
    -------
    m_c, b_c_dual : float
        Coupling mass (kg) and the dual damper's value ``1/b_c`` (in the paper's dual
        units).

    Raises
    ------
    ValueError
        If ``k_c`` or ``b_c`` is outside its range (the message names it).

    Examples
    --------
    >>> from twoport.duality import dual_coupling_parameters
    >>> dual_coupling_parameters(1000.0, 2.0)
    (0.001, 0.5)
    """
    k_c = v.positive("k_c", k_c, "N/m")
    b_c = v.positive("b_c", b_c, "N s/m")
    return 1.0 / k_c, 1.0 / b_c


def dual_substitutions():
    """The paper's correspondence table, as (impedance display, admittance display) pairs.

    Returns
    -------
    list of (str, str)
        Ten pairs, from the port variables to the bounds (12) and (21).

    Examples
    --------
    >>> from twoport.duality import dual_substitutions
    >>> dual_substitutions()[-1]
    ('bound (12) on Re(1/Z_cI)', 'bound (21) on Re(Z_cA)')
    """
    return [
        ("F_h (force at the operator)", "v_h (velocity at the operator)"),
        ("v_h", "F_h"),
        ("Z_dI(z), device impedance", "1/Z_dA(z), display admittance"),
        ("ZOH(z), force transfer", "T(z), velocity transfer"),
        ("-1, velocity transfer", "1, force transfer"),
        ("1/Z_cI(z), coupling admittance", "Z_cA(z), coupling impedance"),
        ("k_c, spring stiffness", "1/m_c, inverse coupling mass"),
        ("b_c, coupling damping", "1/b_c, coupling damper's admittance"),
        ("hybrid matrix H, eq. (7)/(9)", "alternate hybrid matrix G, eq. (16)/(18)"),
        ("bound (12) on Re(1/Z_cI)", "bound (21) on Re(Z_cA)"),
    ]
