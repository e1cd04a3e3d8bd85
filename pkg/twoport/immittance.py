"""Two-port immittance algebra (Section II.B of the paper).

A two-port relates the *efforts* ``e1, e2`` (forces) and *flows* ``f1, f2``
(velocities) at its two terminals.  Following the paper, the flow at port 2
is counted *into* the network, so for the haptic interface
``(e2, f2) = (F_e, -v_e)``; the power delivered to the two-port is
``e1 f1 + e2 f2`` (Section II.B: ``y^T u = F_1 v_1 + F_2 (-v_2)``).

The four immittance forms are

====  ==========================  ==========================
form  output                      input
====  ==========================  ==========================
Z     ``[e1, e2]``                ``[f1, f2]``
Y     ``[f1, f2]``                ``[e1, e2]``
H     ``[e1, f2]``                ``[f1, e2]``
G     ``[f1, e2]``                ``[e1, f2]``
====  ==========================  ==========================

Arrays of parameters have shape ``(2, 2, ...)``: the 2x2 matrix first,
frequency (or any batch) on the trailing axes, as in python-control.
All twelve conversions are built from three exact primitives: full
inversion (Z<->Y, H<->G), partial inversion of port 2 (Z<->H, Y<->G) and
partial inversion of port 1 (Z<->G, Y<->H).  A conversion that does not
exist (division by a zero parameter) raises :class:`ValueError`.
Entries must be finite with magnitude at most ``twoport._validate.P_MAX``
(1e75), so that products of two entries and their squares stay finite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as v

__all__ = [
    "FORMS",
    "TwoPort",
    "as_matrix",
    "z2y",
    "y2z",
    "h2g",
    "g2h",
    "z2h",
    "h2z",
    "y2g",
    "g2y",
    "z2g",
    "g2z",
    "y2h",
    "h2y",
    "convert",
    "to_abcd",
    "from_abcd",
    "cascade",
    "input_impedance",
    "perfect_transparency",
]

FORMS = ("z", "y", "h", "g")


def as_matrix(p11, p12, p21, p22) -> np.ndarray:
    """Stack four parameters (scalars or arrays, ``|p| <= 1e75``) into a ``(2, 2, ...)`` array."""
    p11, p12, p21, p22 = (
        v.complex_array(n, x, v.P_MAX)
        for n, x in (("p11", p11), ("p12", p12), ("p21", p21), ("p22", p22))
    )
    shape = np.broadcast_shapes(*(np.shape(p) for p in (p11, p12, p21, p22)))
    out = np.empty((2, 2) + shape, dtype=complex)
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = p11, p12, p21, p22
    return out


def _divide(num, den, what):
    if np.any(den == 0):
        raise ValueError(
            f"conversion does not exist: {what} = 0 at some frequency (two-port parameters p)"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        out = num / den
    # A tiny (subnormal) determinant can overflow the quotient: say so instead of returning inf.
    return v.finite_result(f"the conversion (division by {what})", out, "two-port parameters p")


def _invert(p):
    """Full inversion: Z<->Y and H<->G."""
    p = v.two_port("p", p)
    det = p[0, 0] * p[1, 1] - p[0, 1] * p[1, 0]
    out = np.array([[p[1, 1], -p[0, 1]], [-p[1, 0], p[0, 0]]])
    return _divide(out, det, "the determinant")


def _swap2(p):
    """Partial inversion of port 2 (exchange e2 and f2): Z<->H and Y<->G."""
    p = v.two_port("p", p)
    d = p[1, 1]
    det = p[0, 0] * p[1, 1] - p[0, 1] * p[1, 0]
    out = np.array([[det, p[0, 1]], [-p[1, 0], np.ones_like(d)]])
    return _divide(out, d, "p22")


def _swap1(p):
    """Partial inversion of port 1 (exchange e1 and f1): Z<->G and Y<->H."""
    p = v.two_port("p", p)
    d = p[0, 0]
    det = p[0, 0] * p[1, 1] - p[0, 1] * p[1, 0]
    out = np.array([[np.ones_like(d), -p[0, 1]], [p[1, 0], det]])
    return _divide(out, d, "p11")


def z2y(z):
    """Impedance matrix to admittance matrix, ``Y = Z^-1``."""
    return _invert(z)


def y2z(y):
    """Admittance matrix to impedance matrix, ``Z = Y^-1``."""
    return _invert(y)


def h2g(h):
    """Hybrid matrix to alternate hybrid matrix, ``G = H^-1``."""
    return _invert(h)


def g2h(g):
    """Alternate hybrid matrix to hybrid matrix, ``H = G^-1``."""
    return _invert(g)


def z2h(z):
    """Impedance matrix to hybrid matrix: ``H = [[det Z, z12], [-z21, 1]] / z22``."""
    return _swap2(z)


def h2z(h):
    """Hybrid matrix to impedance matrix: ``Z = [[det H, h12], [-h21, 1]] / h22``."""
    return _swap2(h)


def y2g(y):
    """Admittance matrix to alternate hybrid matrix (partial inversion of port 2)."""
    return _swap2(y)


def g2y(g):
    """Alternate hybrid matrix to admittance matrix (partial inversion of port 2)."""
    return _swap2(g)


def z2g(z):
    """Impedance matrix to alternate hybrid matrix: ``G = [[1, -z12], [z21, det Z]] / z11``."""
    return _swap1(z)


def g2z(g):
    """Alternate hybrid matrix to impedance matrix (partial inversion of port 1)."""
    return _swap1(g)


def y2h(y):
    """Admittance matrix to hybrid matrix (partial inversion of port 1)."""
    return _swap1(y)


def h2y(h):
    """Hybrid matrix to admittance matrix (partial inversion of port 1)."""
    return _swap1(h)


_CONVERT = {
    ("z", "y"): z2y,
    ("y", "z"): y2z,
    ("h", "g"): h2g,
    ("g", "h"): g2h,
    ("z", "h"): z2h,
    ("h", "z"): h2z,
    ("y", "g"): y2g,
    ("g", "y"): g2y,
    ("z", "g"): z2g,
    ("g", "z"): g2z,
    ("y", "h"): y2h,
    ("h", "y"): h2y,
}


def convert(p, src: str, dst: str):
    """Convert parameters ``p`` from form ``src`` to form ``dst`` (each one of 'z', 'y', 'h',
    'g')."""
    v.choice("src", src, FORMS)
    v.choice("dst", dst, FORMS)
    if src == dst:
        return v.two_port("p", p).copy()
    return _CONVERT[(src, dst)](p)


def to_abcd(p, form: str):
    """Chain (ABCD) matrix: ``[e1, f1] = [[A, B], [C, D]] [e2, -f2]``.

    The chain form is the one in which cascades multiply.  Computed from the
    hybrid form: ``ABCD = -[[det H, h11], [h22, 1]] / h21``.
    """
    h = convert(p, v.choice("form", form, FORMS), "h")
    with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused below
        det = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    return -_divide(np.array([[det, h[0, 0]], [h[1, 1], np.ones_like(det)]]), h[1, 0], "h21")


def from_abcd(t, form: str):
    """Inverse of :func:`to_abcd`: ``H = [[B, det T], [-1, C]] / D``, then to ``form``."""
    v.choice("form", form, FORMS)
    t = v.two_port("t", t)
    with np.errstate(over="ignore", invalid="ignore"):  # a non-finite result is refused below
        det = t[0, 0] * t[1, 1] - t[0, 1] * t[1, 0]
    h = _divide(np.array([[t[0, 1], det], [-np.ones_like(det), t[1, 0]]]), t[1, 1], "D")
    return convert(h, "h", form)


def cascade(a, form_a: str, b, form_b: str, form: str = "h"):
    """Cascade two two-ports (port 2 of ``a`` drives port 1 of ``b``); result in ``form``."""
    ta = to_abcd(a, v.choice("form_a", form_a, FORMS))
    tb = to_abcd(b, v.choice("form_b", form_b, FORMS))
    v.choice("form", form, FORMS)
    with np.errstate(over="ignore", invalid="ignore"):
        t = np.einsum("ij...,jk...->ik...", ta, tb)
    v.finite_result("the chain matrix of the cascade", t, "two-ports a and b")
    return from_abcd(t, form)


def input_impedance(p, form: str, Z_L=None, Y_L=None):
    """Driving-point impedance at port 1 when port 2 is terminated by a one-port.

    The load obeys ``F_2 = Z_L v_2`` (``e2 = -Z_L f2``), i.e. it is passive when
    ``Re Z_L >= 0``.  Give exactly one of ``Z_L`` (use ``np.inf`` for a rigid
    constraint) or ``Y_L = 1/Z_L`` (use ``np.inf`` for a free end, ``Z_L = 0``).

    Per form: ``Z_in = z11 - z12 z21/(z22 + Z_L)``, ``Z_in = h11 - h12 h21/(h22 + Y_L)``,
    ``1/Z_in = y11 - y12 y21/(y22 + Y_L)``, ``1/Z_in = g11 - g12 g21/(g22 + Z_L)``.
    Returns ``np.inf`` where the result is unbounded.
    """
    v.choice("form", form, FORMS)
    if (Z_L is None) == (Y_L is None):
        raise ValueError("give exactly one of Z_L or Y_L")
    p = v.two_port("p", p)
    # The form's natural load: Z_L for Z and G (it adds to p22 as an impedance), Y_L for Y and H.
    wants_Z = form in ("z", "g")
    given = _load("Z_L" if Z_L is not None else "Y_L", Z_L if Z_L is not None else Y_L)
    load = given if wants_Z == (Z_L is not None) else _inverse(given)
    den = p[1, 1] + load
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        frac = np.where(np.isinf(load), 0.0, p[0, 1] * p[1, 0] / np.where(den == 0, 1.0, den))
        out = np.where(den == 0, np.inf, p[0, 0] - frac)
    if np.any(np.isnan(out)):  # a subnormal denominator: no honest finite answer
        raise ValueError(
            "the input impedance overflows: p22 + load is too close to 0 "
            "for the two-port parameters p"
        )
    return _inverse(out) if form in ("y", "g") else out


def _load(name, x):
    """A one-port load: finite with ``|x| <= P_MAX``, or a real ``inf`` (rigid / free end)."""
    a = np.asarray(x) if isinstance(x, (int, float, complex, np.number)) else x
    a = v._array(name, a, "iufc", "a number or an array of numbers (np.inf allowed)")
    a = a.astype(complex)
    if a.size == 0:
        raise ValueError(f"{name} must contain at least one value, got an empty array")
    inf = np.isinf(a.real) & (a.real > 0) & (a.imag == 0)
    if not np.all(inf | (np.abs(a) <= v.P_MAX)):
        raise ValueError(
            f"{name} must be finite with magnitude <= {v.P_MAX:g}, or np.inf "
            "(no NaN, no -inf or complex infinity)"
        )
    return a


def _inverse(x):
    """``1/x`` for immittances, with ``1/0 = inf`` and ``1/inf = 0`` (a free end and a rigid
    one)."""
    x = np.asarray(x, dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        inv = 1.0 / np.where((x == 0) | np.isinf(x), 1.0, x)
    return np.where(x == 0, np.inf, np.where(np.isinf(x), 0.0, inv))


def perfect_transparency():
    """The hybrid matrix of a perfectly transparent interface, eq. (2).

    ``[F_h, -v_e] = [[0, 1], [-1, 0]] [v_h, F_e]``: the operator feels the
    environment's force and the environment moves with the operator.
    """
    return np.array([[0.0, 1.0], [-1.0, 0.0]], dtype=complex)


@dataclass(frozen=True)
class TwoPort:
    """A linear two-port sampled on a frequency grid.

    Parameters
    ----------
    p : ndarray, shape (2, 2, N)
        Immittance parameters, frequency on the last axis.
    form : {'z', 'y', 'h', 'g'}
        Which immittance matrix ``p`` is.
    w : ndarray, shape (N,)
        Angular frequencies in rad/s.
    """

    p: np.ndarray
    form: str
    w: np.ndarray

    def __post_init__(self):
        v.choice("form", self.form, FORMS)
        p = v.two_port("p", self.p)
        w = v.real_array("w", self.w)
        if w.shape != p.shape[2:]:
            if w.size != p[0, 0].size:
                raise ValueError(
                    f"w must have one frequency per entry of p.shape[2:] = {p.shape[2:]}, "
                    f"got shape {w.shape}"
                )
            w = w.reshape(p.shape[2:])
        object.__setattr__(self, "p", p)
        object.__setattr__(self, "w", w)

    def to(self, form: str) -> "TwoPort":
        """The same network in another immittance form."""
        return TwoPort(convert(self.p, self.form, form), form, self.w)

    def input_impedance(self, Z_L=None, Y_L=None):
        """Impedance seen at port 1 with port 2 terminated (see :func:`input_impedance`)."""
        return input_impedance(self.p, self.form, Z_L=Z_L, Y_L=Y_L)
