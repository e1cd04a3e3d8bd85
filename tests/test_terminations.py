"""The criterion means what it says: closed loops with passive terminations.

Llewellyn's criterion (1) promises that a two-port passing it cannot be made
unstable by *any* pair of passive terminations, and that one failing it can.
Here both interfaces are closed with concrete passive one-ports and the
closed-loop poles are computed from a characteristic polynomial derived in
this file (not with the library's matrices).

Model (sampled, everything a rational function of z)
----------------------------------------------------
Terminations: a mass-spring-damper ``m s + b + k/s`` discretised with
Tustin's rule.  On the unit circle its impedance is
``b + j((2m/T) tan x - (kT/2) cot x)`` (``x = wT/2``): real part ``b >= 0``
and only simple poles on the circle (``z = -1`` from the mass, ``z = 1`` from
the spring), i.e. a passive (positive-real) discrete impedance.  Plus the two
limits: rigid (``Z = inf``) and free (``Z = 0``).  Each termination is
written ``Z = N/D`` with only the elements that are present (minimal).

Impedance interface (Figs. 3, 4; eqs. 3-8).  The operator grips the device,
``F_h = -Z_h v`` (it absorbs power); device (3)-(7):
``F_h = Z_dI v + ZOH F_d``; coupling: ``F_d = F_e = Z_cI (v - v_e)``;
environment ``F_e = Z_e v_e``.  Eliminating, ``v`` is non-zero only where::

    Phi_I = (Z_h + Z_dI)(Z_e + Z_cI) + ZOH Z_cI Z_e = 0.

(This fixes the lower-left entry of (9) to -1; with the printed +1 the
library's matrix would not match this model, see
``test_closed_loop_model_matches_library_interfaces``.)

Admittance interface (Figs. 5, 6; eqs. 13-18).  Device with the PI loop:
``v = F_h/Z_dA + T(z) v_com``; coupling, second row of (18) with
``v_com = v_e``: ``F_e = F_h - Z_cA v_e``; ``F_e = Z_e v_e``,
``F_h = -Z_h v``::

    Phi_A = (Z_dA + Z_h)(Z_e + Z_cA) + Z_h ZOH K_PI = 0.

Clearing all denominators gives polynomials ``P = M Phi`` with ``M`` the
product of the subsystems' denominators (``2z`` from ZOH, ``z + 1`` from the
device, ``z - 1`` from the coupling's or the PI's integrator, the
terminations' ``D``).  Coefficients are exact rationals (``fractions``), the
roots are found with mpmath at 40 digits.

Marginal roots at z = +-1.  When two subsystems share a pole on the unit
circle (the operator's Tustin mass and the device's, both at ``z = -1``), or
a zero of one cancels a pole of the other (the operator's Tustin spring,
whose admittance vanishes at ``z = 1``, against the spring of coupling plus
environment), ``P`` and ``M`` have an exact common factor ``z -+ 1``.  This is a
hidden mode exactly on the unit circle (a redundant position state, or a
Tustin-differentiator state shared by two rigidly joined masses): bounded,
invisible at the ports, and not something an immittance criterion speaks
about.  Such factors are divided out exactly, never more often than ``M``
contains them; any *other* root on or outside the circle counts as unstable.

Destabilising a coupling that violates (12) or (21) takes tuned terminations
(Llewellyn's criterion quantifies over all passive immittances): first a
seeded random search, then differential evolution over the six MSD
parameters (float polynomials expanded about z = +-1 for speed, contracted
from pieces computed exactly; every reported radius is recomputed exactly,
mpmath starting from the double-precision roots), and independently a
construction at the frequencies where (1) fails: the lossless environment that
minimises the real part of the operator-port input immittance, and an operator
equal to minus that input immittance (a root on the circle), with its damping
then lowered.
"""

import functools
import math
from fractions import Fraction as Fr

import mpmath
import numpy as np
import pytest
from scipy.linalg import lapack
from scipy.optimize import differential_evolution

import twoport as tp

mpmath.mp.dps = 40

M0, B0, T0 = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
KP0, KI0 = tp.defaults.ADMITTANCE["K_p"], tp.defaults.ADMITTANCE["K_i"]
TOL = 1e-9  # no closed-loop pole may lie outside |z| = 1 + TOL
UNSTABLE = 1e-8  # a destabilised loop must have a pole beyond |z| = 1 + UNSTABLE (exact roots)


# --------------------------------------------------------- polynomial algebra
# ascending coefficient lists; exact with Fractions, fast with floats


def padd(*ps):
    n = max(len(p) for p in ps)
    return [sum((p[i] for p in ps if i < len(p)), 0) for i in range(n)]


def pmul(*ps):
    out = [1]
    for q in ps:
        r = [0] * (len(out) + len(q) - 1)
        for i, a in enumerate(out):
            if a:
                for j, c in enumerate(q):
                    r[i + j] += a * c
        out = r
    return out


def pscale(p, c):
    return [c * a for a in p]


def trim(p):
    p = list(p)
    while len(p) > 1 and p[-1] == 0:
        p.pop()
    return p


ONE = [1]
# z - 1, z + 1, z as polynomials in the variable of a basis:
#   'z'  exact path: Fractions, powers of z;
#   's'  fast path: floats, powers of s = z - 1 (roots near z = 1, the slow modes, stay well
#        conditioned and the cancellations at z = 1 are exact zero coefficients);
#   't'  fast path: floats, powers of t = z + 1 (the same near z = -1, the Nyquist modes).
# (radius_fast gets its s and t polynomials by exact shifts of exact pieces instead, see
# there; the float 's' basis is what test_closed_loop_model_matches_library_interfaces uses.)
BASIS = {
    "z": ([-1, 1], [1, 1], [0, 1]),
    "s": ([0.0, 1.0], [2.0, 1.0], [1.0, 1.0]),
    "t": ([-2.0, 1.0], [0.0, 1.0], [-1.0, 1.0]),
}
SHIFT = {"s": 1.0, "t": -1.0}  # z = variable + shift


def divide_root(p, r):
    """``p / (z - r)`` if ``r`` is an exact root of ``p``, else None (synthetic division)."""
    d = trim(p)[::-1]
    if len(d) < 2:
        return None
    out = [d[0]]
    for a in d[1:-1]:
        out.append(a + r * out[-1])
    if d[-1] + r * out[-1] != 0:
        return None
    return out[::-1]


def _num(x, basis):
    return Fr(x) if basis == "z" else float(x)


# ------------------------------------------------------------- terminations

RIGID = "rigid"
FREE = "free"


def msd(term, T, basis="z"):
    """Tustin impedance of m s + b + k/s as (N, D), minimal; 'rigid' -> (1, 0), 'free' -> (0, 1).

    ``basis``: 'z' (exact, Fractions), 's' or 't' (floats, powers of z - 1 or z + 1).
    """
    if term == RIGID:
        return [1], [0]
    m, b, k = term if term != FREE else (0.0, 0.0, 0.0)
    m, b, k, T = (_num(v, basis) for v in (m, b, k, T))
    ZM1, ZP1, _ = BASIS[basis]
    D = pmul(ZP1 if m else ONE, ZM1 if k else ONE)
    N = [0]
    if m:
        N = padd(N, pmul(pscale(ZM1, 2 * m / T), ZM1 if k else ONE))
    if b:
        N = padd(N, pscale(D, b))
    if k:
        N = padd(N, pmul(pscale(ZP1, k * T / 2), ZP1 if m else ONE))
    return trim(N), trim(D)


def msd_value(term, x, T):
    """The same impedance on the unit circle, z = exp(2jx) (numpy)."""
    if term == RIGID:
        return np.full_like(x, np.inf, dtype=complex)
    m, b, k = term if term != FREE else (0.0, 0.0, 0.0)
    return b + 1j * ((2 * m / T) * np.tan(x) - (k * T / 2) / np.tan(x))


# ------------------------------------------------------ closed-loop polynomials


def _den(D):
    """A rigid termination (D = 0) is a constraint, not a subsystem with poles.

    It adds nothing to M.
    """
    return D if any(D) else ONE


def char_impedance(m, b, T, k_c, b_c, h, e, basis="z"):
    """P = M Phi_I and M for operator ``h`` and environment ``e`` (terminations)."""
    m, b, T, k_c, b_c = (_num(v, basis) for v in (m, b, T, k_c, b_c))
    ZM1, ZP1, ZZ = BASIS[basis]
    Nh, Dh = msd(h, T, basis)
    Ne, De = msd(e, T, basis)
    Nd = padd(pscale(ZM1, 2 * m / T), pscale(ZP1, b))  # Z_dI = Nd/(z + 1)
    Nc = padd(pscale(ZM1, b_c), [k_c * T])  # Z_cI = Nc/(z - 1)
    A = padd(pmul(Nh, ZP1), pmul(Nd, Dh))  # (Z_h + Z_dI)(z + 1) Dh
    E = padd(pmul(Ne, ZM1), pmul(Nc, De))  # (Z_e + Z_cI)(z - 1) De
    P = padd(pmul(pscale(ZZ, 2), A, E), pmul(ZP1, ZP1, Nc, Ne, Dh))
    M = pmul(pscale(ZZ, 2), ZP1, ZM1, _den(Dh), _den(De))
    return trim(P), trim(M)


def char_admittance(m, b, T, K_p, K_i, m_c, b_c, h, e, basis="z"):
    """P = M Phi_A and M; ``m_c = inf`` is a pure damper."""
    m, b, T, K_p, K_i, b_c = (_num(v, basis) for v in (m, b, T, K_p, K_i, b_c))
    ZM1, ZP1, ZZ = BASIS[basis]
    Nh, Dh = msd(h, T, basis)
    Ne, De = msd(e, T, basis)
    Nd = padd(pscale(ZM1, 2 * m / T), pscale(ZP1, b))  # Z_dI = Nd/(z + 1)
    Nk, Dk = ([K_p], ONE) if K_i == 0 else (padd(pscale(ZM1, K_p), [K_i * T]), ZM1)  # K_PI = Nk/Dk
    if math.isinf(m_c):
        Nca, Dca = [b_c], ONE
    else:
        m_c = _num(m_c, basis)
        Nca, Dca = (
            pscale(ZM1, b_c * m_c),
            padd(pscale(ZM1, m_c), [b_c * T]),
        )  # Z_cA = 1/(1/b_c + T/(m_c (z-1)))
    # (Z_dA + Z_h) 2z(z+1) Dk Dh, with Z_dA = [2z Dk Nd + (z+1)^2 Nk] / (2z(z+1) Dk)
    B = padd(
        pmul(padd(pmul(pscale(ZZ, 2), Dk, Nd), pmul(ZP1, ZP1, Nk)), Dh),
        pmul(pscale(ZZ, 2), ZP1, Dk, Nh),
    )
    E = padd(pmul(Ne, Dca), pmul(Nca, De))  # (Z_e + Z_cA) De Dca
    P = padd(pmul(B, E), pmul(Nh, Nk, ZP1, ZP1, De, Dca))
    M = pmul(pscale(ZZ, 2), ZP1, Dk, _den(Dh), _den(De), Dca)
    return trim(P), trim(M)


def closed_loop_poles(P, M):
    """Exact cancellation of common factors z -+ 1 of P and M, then 40-digit roots of the rest.

    Returns (roots, cancelled) with cancelled = {1: n, -1: n}.  Fails if P is
    identically zero or keeps an exact root at z = +-1 (a marginal closed-loop
    mode that is not a cancellation).
    """
    P, M = trim(P), trim(M)
    assert any(P), "degenerate loop: the characteristic polynomial vanishes"
    cancelled = {}
    for r in (1, -1):
        n = 0
        while True:
            p2, m2 = divide_root(P, r), divide_root(M, r)
            if p2 is None or m2 is None:
                break
            P, M, n = p2, m2, n + 1
        cancelled[r] = n
        assert divide_root(P, r) is None, f"an uncancelled closed-loop root at z = {r}"
    if len(P) < 2:
        return [], cancelled
    coeffs = [mpmath.mpf(a.numerator) / a.denominator for a in P[::-1]]
    roots = mpmath.polyroots(coeffs, maxsteps=400, extraprec=50, roots_init=_float_roots(P))
    return roots, cancelled


def _float_roots(P):
    """Double-precision roots of P, the starting point of mpmath's Durand-Kerner iteration.

    Only for speed (mpmath's polyroots took ~40 % of this file's time): from these
    starting points the iteration takes ~3 steps instead of dozens, with the same step
    limit and stopping rule (every correction below 1e-40), and 50 extra bits of working
    precision instead of 300 halve the cost of each step.  Measured 2026-12-21 over all
    858 root computations of this file, and over the 858 of its previous version
    (mpmath's own start, extraprec=300): every call converges and the roots, hence their
    moduli, are the same to the last of the 40 digits (difference 0); with extraprec=20
    all still converge (moduli within 4e-41), with 10 some do not.
    Coincident starting points would never separate, so then mpmath's own are used.
    """
    init = [complex(r) for r in np.roots(np.array([float(a) for a in P[::-1]]))]
    if len(set(init)) < len(init) or not all(map(np.isfinite, init)):
        return None
    return [mpmath.mpc(r) for r in init]


def radius_exact(P, M):
    roots, _ = closed_loop_poles(P, M)
    return max((float(abs(r)) for r in roots), default=0.0)


def taylor_shift(p, c):
    """Coefficients of p(y + c) in powers of y (exact with Fractions; Horner's scheme)."""
    q = [0]
    for a in reversed(p):
        q = padd(pmul(q, [c, 1]), [a])
    return q


def _shifted_floats(p, length):
    """Exact p (powers of z) as floats in powers of s = z - 1 and t = z + 1, shape (2, length).

    The shift is exact, so a root of p at z = 1 (z = -1) of multiplicity n gives exactly
    n zero low coefficients in the s (t) row, whatever the rounding to floats.
    """
    out = np.zeros((2, length))
    for x, basis in enumerate("st"):
        q = trim(taylor_shift(p, int(SHIFT[basis])))  # z = y + shift; int keeps it exact
        out[x, : len(q)] = [float(a) for a in q]
    return out


def _structure(term):
    """Which elements a termination has: 'rigid', or the presence of (m, b, k)."""
    if term == RIGID:
        return RIGID
    return tuple(v != 0 for v in (term if term != FREE else (0.0, 0.0, 0.0)))


@functools.cache
def _term_generators(structure, T):
    """msd's (N, D) as linear functions of (1, m, b, k) for one structure, in the s and t bases.

    Array G of shape (4, 2 bases, 2 [N, D], 3 coefficients) with
    ``(N, D) = G[0] + m G[1] + b G[2] + k G[3]``: msd is linear in the elements that are
    present (D depends only on which are), so G[i] is an exact difference of two msd
    calls (Fractions), shifted exactly to s and t and only then rounded.
    """
    G = np.zeros((4, 2, 2, 3))
    if structure == RIGID:
        N, D = msd(RIGID, T)
        G[0, :, 0], G[0, :, 1] = _shifted_floats(N, 3), _shifted_floats(D, 3)
        return G
    ones = [1.0 if present else 0.0 for present in structure]
    N1, D = msd(tuple(ones), T)
    G[0, :, 1] = _shifted_floats(D, 3)
    for i, present in enumerate(structure):
        if present:
            bumped = [2.0 * v if j == i else v for j, v in enumerate(ones)]
            N2, D2 = msd(tuple(bumped), T)
            assert D2 == D
            G[1 + i, :, 0] = _shifted_floats(padd(N2, pscale(N1, -1)), 3)
    return G


def _term_coeffs(term, T):
    """(N, D) of a termination in the s and t bases, shape (2 bases, 2, 3), from its generators."""
    structure = _structure(term)
    p = [1.0, *map(float, term)] if term not in (RIGID, FREE) else [1.0, 0.0, 0.0, 0.0]
    return (np.array(p) @ _term_generators(structure, T).reshape(4, -1)).reshape(2, 2, 3)


@functools.cache
def _fast_kernels(charfun, T):
    """The loop's P as a bilinear form in the terminations' (N, D): kernel array for einsum.

    Both char_* are bilinear in (N_h, D_h) and (N_e, D_e) (each of P's terms has one factor
    of each), so ``P = sum_uv K_uv u_h v_e`` with K_NN = P(rigid, rigid) (N = 1, D = 0),
    K_ND = P(rigid, free), K_DN = P(free, rigid), K_DD = P(free, free), computed exactly
    and shifted exactly to s and t.  Checked exactly (Fractions) against charfun itself on
    a generic pair.  Returned as K[x, u, v, i, j, k] = K_uv[k - i - j] in basis x, so that
    one einsum over the terminations' coefficients gives P's coefficients.
    """
    ends = (RIGID, FREE)  # u, v = N, D
    K = [[trim(charfun(h, e)[0]) for e in ends] for h in ends]
    h, e = (0.37, 1.9, 470.0), (0.023, 4.1, 2.9e4)  # generic: every element present
    (Nh, Dh), (Ne, De) = msd(h, T), msd(e, T)
    P = padd(*(pmul(K[u][v], (Nh, Dh)[u], (Ne, De)[v]) for u in (0, 1) for v in (0, 1)))
    assert trim(P) == charfun(h, e)[0], "P is not bilinear in the terminations' (N, D)"
    n = max(len(k) for row in K for k in row)
    out = np.zeros((2, 2, 2, 3, 3, n + 4))
    for u in (0, 1):
        for v in (0, 1):
            Kuv = _shifted_floats(K[u][v], n)
            for i in range(3):
                for j in range(3):
                    out[:, u, v, i, j, i + j : i + j + n] = Kuv
    return out


def radius_fast(charfun, pair, delta=1e-3, T=T0):
    """Float spectral radius, the search objective (``T``: the loop's sampling period).

    Roots with Re z > 0 from powers of z - 1, the others from z + 1.

    Each root is taken from the expansion about the nearer of z = +-1, where clustered
    slow or Nyquist modes are well conditioned; the cancellations there are exact zero
    coefficients and are dropped (agreement with the exact path: ~1e-13 on random
    terminations).  Roots within ``delta`` of z = +-1 are left out of the objective:
    otherwise the plateau of slow, nearly marginal modes (|z| -> 1 from inside, soft
    springs) traps the optimiser.  Every reported radius is the exact one, all roots.

    Written for speed (tens of thousands of calls; the list arithmetic and np.roots cost
    ~0.4 ms a call): the float polynomials are contracted in one einsum from pieces that
    were computed exactly and shifted exactly to s and t before rounding, the loop's
    kernels (``_fast_kernels``) and the terminations' generators (``_term_generators``).
    A zero low coefficient of P there is a sum of products each with an exact zero factor,
    so it is exactly zero.  Checked over all 21,720 calls of this file (2026-12-21): the
    number of low zeros dropped equals the exact multiplicity of z = 1 (s) and z = -1 (t)
    as a root of the exact P, the degree is the exact degree, and the objective agrees
    with the previous version's (list arithmetic in s and t, np.roots) to 1.1e-12.  The
    roots are np.roots' (its companion matrix, and LAPACK's dgeev, which np.linalg.eigvals
    calls, here without numpy's per-call checks: bit-identical to np.roots on 2000 random
    companion matrices); the loop over at most 2 x 10 roots is plain Python, faster than
    numpy for so few.
    """
    P = np.einsum(
        "xui,xvj,xuvijk->xk",
        _term_coeffs(pair[0], T),
        _term_coeffs(pair[1], T),
        _fast_kernels(charfun, T),
    )
    radius = 0.0
    for c, shift in zip(P, (1.0, -1.0)):  # powers of s = z - 1, then of t = z + 1
        nz = np.flatnonzero(c)  # drop the exact zeros: high (degree) and low (cancellations)
        if nz.size < 2:
            continue
        c = c[nz[0] : nz[-1] + 1]
        A = np.eye(len(c) - 1, k=-1)  # np.roots' companion matrix
        A[0] = -c[-2::-1] / c[-1]
        wr, wi = lapack.dgeev(A, compute_vl=0, compute_vr=0)[:2]
        for y in (wr + 1j * wi).tolist():
            z = y + shift
            if (z.real > 0) == (shift > 0) and abs(z - 1) > delta and abs(z + 1) > delta:
                radius = max(radius, abs(z))
    return radius


def unstable_root(P, M):
    """The closed-loop pole of largest modulus (mpmath complex)."""
    roots, _ = closed_loop_poles(P, M)
    return max(roots, key=abs)


# ---------------------------------------------------------- random terminations


def random_termination(rng, T):
    """A seeded random passive termination: rigid, free, lossless or lossy, possibly resonant."""
    u = rng.random()
    if u < 0.08:
        return RIGID
    if u < 0.16:
        return FREE
    if u < 0.5:  # resonant: m w_r^2 = k, w_r anywhere up to Nyquist, light damping (sometimes none)
        w_r = 10 ** rng.uniform(0, math.log10(math.pi / T))
        m = 10 ** rng.uniform(-4, 2)
        b = 0.0 if rng.random() < 0.3 else 10 ** rng.uniform(-3, 2)
        return (m, b, m * w_r * w_r)
    m = 0.0 if rng.random() < 0.25 else 10 ** rng.uniform(-4, 1.5)
    b = 0.0 if rng.random() < 0.25 else 10 ** rng.uniform(-2, 4)
    k = 0.0 if rng.random() < 0.25 else 10 ** rng.uniform(0, 7.5)
    return FREE if m == b == k == 0 else (m, b, k)


def _params_to_terms(v, lows):
    """Search vector of log10 (m_h, b_h, k_h, m_e, b_e, k_e).

    The lowest decade of each bound means 'absent'.
    """
    vals = [0.0 if vi <= lo + 1.0 else 10.0**vi for vi, lo in zip(v, lows)]
    h, e = tuple(vals[:3]), tuple(vals[3:])
    return (FREE if not any(h) else h), (FREE if not any(e) else e)


BOUNDS = [(-7, 2), (-5, 4), (-3, 9), (-7, 2), (-5, 4), (-3, 9)]


def _best_exact(charfun, candidates, k=12):
    """Re-check the k best candidates (by the fast radius) exactly; the best verified one."""
    best = (0.0, None)
    seen = set()
    for r_fast, pair in sorted(candidates, key=lambda c: -c[0]):
        if pair in seen:
            continue
        seen.add(pair)
        r = radius_exact(*charfun(*pair))
        if r > best[0]:
            best = (r, pair)
        if len(seen) >= k:
            break
    return best


def search_destabilising(charfun, seed, n_random=300, de_iter=40):
    """Seeded random search, then differential evolution over MSD terminations.

    Returns ((operator, environment), exact spectral radius, which stage found it).
    """
    rng = np.random.default_rng(seed)
    cands = []
    for _ in range(n_random):
        pair = (random_termination(rng, T0), random_termination(rng, T0))
        cands.append((radius_fast(charfun, pair), pair))
    r, pair = _best_exact(charfun, cands)
    if r > 1 + UNSTABLE:
        return pair, r, "random"
    lows = [lo for lo, _ in BOUNDS]
    seen = []

    def obj(v):
        pair = _params_to_terms(v, lows)
        rf = radius_fast(charfun, pair)
        seen.append((rf, pair))
        return -rf

    differential_evolution(obj, BOUNDS, seed=seed, maxiter=de_iter, popsize=12, tol=0, polish=False)
    r, pair = _best_exact(charfun, seen)
    return pair, r, "differential evolution"


# ------------------------------------------------ constructive (worst frequency)


def impedance_H(x, m, b, T, k_c, b_c):
    """Own unit-circle values of the hybrid matrix: [[Z_dI, ZOH], [-1, 1/Z_cI]]."""
    e = np.exp(1j * x)
    zm1, zp1, z = 2j * np.sin(x) * e, 2 * np.cos(x) * e, e * e
    return (2 * m / T) * zm1 / zp1 + b, zp1 / (2 * z), -np.ones_like(zm1), 1 / (b_c + k_c * T / zm1)


def admittance_G(x, m, b, T, K_p, K_i, m_c, b_c):
    """Own unit-circle values of the alternate hybrid matrix: [[1/Z_dA, -T(z)], [1, Z_cA]]."""
    e = np.exp(1j * x)
    zm1, zp1, z = 2j * np.sin(x) * e, 2 * np.cos(x) * e, e * e
    zoh = zp1 / (2 * z)
    kpi = K_p + K_i * T / zm1
    Z_dA = (2 * m / T) * zm1 / zp1 + b + zoh * kpi
    Y_cA = 1 / b_c + (0.0 if math.isinf(m_c) else T / (m_c * zm1))
    return 1 / Z_dA, -zoh * kpi / Z_dA, np.ones_like(zm1), (1 / Y_cA) * np.ones_like(zm1)


def _realise(Zv, x, T):
    """A Tustin mass-or-spring plus damper with impedance Zv at x (Re Zv >= 0)."""
    X = Zv.imag
    if X >= 0:
        return (X * T / (2 * math.tan(x)), Zv.real, 0.0)
    return (0.0, Zv.real, -2 * X * math.tan(x) / T)


def conjugate_match(p, x, form, T):
    """Passive terminations that put a closed-loop pole on the circle at x where (1) fails.

    Port 2 gets the lossless load that minimises Re of the port-1 input immittance,
    ``p_in = p11 - (|P| + Re P)/(2 Re p22)``; port 1 gets ``-p_in`` (passive when Re p_in < 0).
    """
    p11, p12, p21, p22 = p
    P = p12 * p21
    D = 2 * p22.real / (1 + np.exp(-1j * np.angle(P)))
    q2 = D - p22  # lossless (Re q2 = 0)
    q1 = -(p11 - P / D)
    assert q1.real > 0
    if form == "h":  # q1 = Z_h, q2 = Y_e
        Z_h, Z_e = q1, 1 / q2
    else:  # q1 = Y_h, q2 = Z_e
        Z_h, Z_e = 1 / q1, q2
    h = _realise(Z_h, x, T)
    e = _realise(complex(0.0, Z_e.imag), x, T)
    return h, e


def constructive_destabilise(charfun, pfun, T, form, n_candidates=40):
    """Scan the band where (1) fails, conjugate-match there, vary the operator damping.

    Returns the best pair.
    """
    x = np.linspace(1e-4, np.pi / 2 - 1e-6, 20001)
    p = pfun(x)
    P = p[1] * p[2]
    margin = p[0].real - (np.abs(P) + P.real) / (2 * p[3].real)
    bad = np.flatnonzero(margin < 0)
    assert bad.size, "criterion (1) holds everywhere: nothing to destabilise"
    order = bad[np.argsort(margin[bad] / np.abs(p[0][bad]))]
    cands = np.unique(
        np.concatenate([order[:5], bad[np.linspace(0, bad.size - 1, n_candidates).astype(int)]])
    )
    found = []
    for i in cands:
        h, e = conjugate_match([c[i] for c in p], float(x[i]), form, T)
        for s in (0.0, 0.5, 0.9, 0.99, 1.01, 2.0):
            hs = (h[0], h[1] * s, h[2])
            found.append((radius_fast(charfun, (hs, e)), (hs, e), float(x[i])))
    x_of = {pair: xi for _, pair, xi in found}
    r, pair = _best_exact(charfun, [(rf, pair) for rf, pair, _ in found])
    return r, pair, x_of[pair]


# ------------------------------------------------------------------- fixtures

STIFF = tp.max_stiffness_coupling(M0, B0, T0)
ADM_DESIGN = tp.design_admittance(M0, B0, T0, KP0, KI0, math.inf)


def imp_loop(k_c, b_c):
    return lambda h, e, basis="z": char_impedance(M0, B0, T0, k_c, b_c, h, e, basis)


def adm_loop(b_c):
    return lambda h, e, basis="z": char_admittance(M0, B0, T0, KP0, KI0, math.inf, b_c, h, e, basis)


# ---------------------------------------------------------------------- tests


def test_terminations_are_passive():
    rng = np.random.default_rng(0)
    x = np.linspace(1e-4, np.pi / 2 - 1e-4, 2001)
    for _ in range(100):
        t = random_termination(rng, T0)
        if t in (RIGID, FREE):
            continue
        Z = msd_value(t, x, T0)
        assert np.all(Z.real >= 0)
        N, D = msd(t, T0)
        # poles only at z = +-1, simple
        assert (
            all(abs(abs(complex(r)) - 1) < 1e-12 for r in np.roots(np.array(D[::-1], dtype=float)))
            or len(D) == 1
        )
        assert len(D) - 1 == (t[0] != 0) + (t[2] != 0)
        # the polynomial form evaluates to the same impedance
        z = np.exp(2j * x[::97])
        Nv = np.polyval(np.array(N[::-1], dtype=float), z)
        Dv = np.polyval(np.array(D[::-1], dtype=float), z)
        np.testing.assert_allclose(Nv / Dv, msd_value(t, x[::97], T0), rtol=1e-7, atol=1e-9)


def test_closed_loop_model_matches_library_interfaces():
    """Phi/(...) equals Z_h + Z_in with Z_in from the library's (9) and (18).

    (Not the printed (9).)
    """
    rng = np.random.default_rng(1)
    w = np.array([3.0, 300.0, 1349.0, 2500.0, 3100.0])
    x = w * T0 / 2
    z = np.exp(1j * w * T0)
    s = 2j * np.sin(x) * np.exp(1j * x)  # z - 1: the fast polynomials are in powers of s
    k_c, b_c = 0.9 * STIFF.k_c_max, STIFF.b_c
    H = tp.impedance_interface_hybrid(w, M0, B0, T0, k_c, b_c)
    H_printed = tp.impedance_interface_hybrid(w, M0, B0, T0, k_c, b_c, sign="printed")
    b_ca = 1.1 * ADM_DESIGN.b_c_min
    G = tp.admittance_interface_alt_hybrid(w, M0, B0, T0, KP0, KI0, math.inf, b_ca)
    ZcI = b_c + k_c * T0 / (z - 1)
    Z_dA = tp.Z_dA(z, M0, B0, T0, KP0, KI0)
    for _ in range(20):
        h, e = random_termination(rng, T0), random_termination(rng, T0)
        if RIGID in (h, e) or FREE in (h, e):
            continue
        Zh, Ze = msd_value(h, x, T0), msd_value(e, x, T0)
        P, M = char_impedance(M0, B0, T0, k_c, b_c, h, e, "s")
        Phi = np.polyval(np.array(P[::-1]), s) / np.polyval(np.array(M[::-1]), s)
        np.testing.assert_allclose(Phi / (Ze + ZcI), Zh + H.input_impedance(Z_L=Ze), rtol=1e-6)
        P, M = char_admittance(M0, B0, T0, KP0, KI0, math.inf, b_ca, h, e, "s")
        Phi = np.polyval(np.array(P[::-1]), s) / np.polyval(np.array(M[::-1]), s)
        np.testing.assert_allclose(
            Phi / (Z_dA * (Ze + b_ca) * Zh), 1 / Zh + 1 / G.input_impedance(Z_L=Ze), rtol=1e-6
        )
    # with moderate terminations the port-1 input impedance itself is resolved:
    # it is (9) with -1, not +1
    h, e = (0.05, 2.0, 300.0), (0.01, 1.0, 2e4)
    Zh, Ze = msd_value(h, x, T0), msd_value(e, x, T0)
    P, M = char_impedance(M0, B0, T0, k_c, b_c, h, e, "s")
    Zin = np.polyval(np.array(P[::-1]), s) / np.polyval(np.array(M[::-1]), s) / (Ze + ZcI) - Zh
    np.testing.assert_allclose(Zin, H.input_impedance(Z_L=Ze), rtol=1e-8)
    assert not np.allclose(Zin, H_printed.input_impedance(Z_L=Ze), rtol=1e-2)


def test_free_and_rigid_limits_give_known_poles():
    """Operator and environment free: the coupling's and the device's own poles.

    The coupling's z = 1 - k_c T/b_c, the device's (2m - bT)/(2m + bT).
    """
    k_c, b_c = 4000.0, 8.0
    roots, _ = closed_loop_poles(*char_impedance(M0, B0, T0, k_c, b_c, FREE, FREE))
    got = sorted(complex(r).real for r in roots if abs(r) > 1e-30)
    assert got == pytest.approx(
        sorted([1 - k_c * T0 / b_c, (2 * M0 - B0 * T0) / (2 * M0 + B0 * T0)]), rel=1e-12
    )
    # admittance display with a free operator: the inner PI loop's poles
    roots, _ = closed_loop_poles(
        *char_admittance(M0, B0, T0, KP0, KI0, math.inf, 5000.0, FREE, FREE)
    )
    inner = tp.inner_loop_poles(M0, B0, T0, KP0, KI0)
    for p in inner:
        assert min(abs(complex(r) - p) for r in roots) < 1e-9


def _random_pairs(seed, n):
    rng = np.random.default_rng(seed)
    return [(random_termination(rng, T0), random_termination(rng, T0)) for _ in range(n)]


@pytest.mark.parametrize(
    "k_c,b_c",
    [(0.9 * STIFF.k_c_max, STIFF.b_c), (0.5 * tp.design_impedance(M0, B0, T0, 4.0).k_c_max, 4.0)],
)
def test_satisfying_impedance_coupling_is_stable_for_random_passive_terminations(k_c, b_c):
    assert tp.check_impedance(M0, B0, T0, k_c, b_c).unconditionally_stable
    loop = imp_loop(k_c, b_c)
    worst, n_cancel = 0.0, 0
    for h, e in _random_pairs(2, 200):
        P, M = loop(h, e)
        roots, cancelled = closed_loop_poles(P, M)
        n_cancel += sum(cancelled.values())
        r = max((float(abs(q)) for q in roots), default=0.0)
        assert r <= 1 + TOL, (h, e, r)
        worst = max(worst, r)
    assert (
        worst > 0.99
    )  # the set does probe slow, nearly marginal loops (the interface is marginal at DC)
    assert n_cancel > 0  # and it exercised the cancellations at z = +-1


def test_satisfying_admittance_coupling_is_stable_for_random_passive_terminations():
    b_c = 1.1 * ADM_DESIGN.b_c_min
    assert tp.check_admittance(M0, B0, T0, KP0, KI0, math.inf, b_c).unconditionally_stable
    loop = adm_loop(b_c)
    for h, e in _random_pairs(3, 200):
        r = radius_exact(*loop(h, e))
        assert r <= 1 + TOL, (h, e, r)


# beyond the stiffest spring (tight at 214.8 Hz, the 1.3x also at DC), and a pure damper above 8 b
VIOLATING_IMPEDANCE = [
    (1.3 * STIFF.k_c_max, STIFF.b_c),
    (1.05 * STIFF.k_c_max, STIFF.b_c),
    (0.0, 12.0 * B0),
    (0.0, 8.5 * B0),
]
VIOLATING_ADMITTANCE = [0.7 * ADM_DESIGN.b_c_min, 0.95 * ADM_DESIGN.b_c_min]


@pytest.mark.parametrize("k_c,b_c", VIOLATING_IMPEDANCE)
def test_search_destabilises_violating_impedance_coupling(k_c, b_c):
    assert not tp.check_impedance(M0, B0, T0, k_c, b_c).unconditionally_stable
    (h, e), r, how = search_destabilising(imp_loop(k_c, b_c), seed=4)
    assert r > 1 + UNSTABLE, (how, h, e, r)
    assert radius_exact(*imp_loop(k_c, b_c)(h, e)) == r


@pytest.mark.parametrize("k_c,b_c", VIOLATING_IMPEDANCE)
def test_conjugate_match_destabilises_violating_impedance_coupling(k_c, b_c):
    r_fast, (h, e), x = constructive_destabilise(
        imp_loop(k_c, b_c), lambda x: impedance_H(x, M0, B0, T0, k_c, b_c), T0, "h"
    )
    P, M = imp_loop(k_c, b_c)(h, e)
    assert radius_exact(P, M) > 1 + UNSTABLE
    # the growing mode oscillates near the frequency the termination was tuned to
    q = complex(unstable_root(P, M))
    assert abs(abs(np.angle(q)) - 2 * x) < 0.05 * 2 * x + 1e-3


@pytest.mark.parametrize("b_c", VIOLATING_ADMITTANCE)
def test_search_destabilises_violating_admittance_coupling(b_c):
    assert not tp.check_admittance(M0, B0, T0, KP0, KI0, math.inf, b_c).unconditionally_stable
    (h, e), r, how = search_destabilising(adm_loop(b_c), seed=5)
    assert r > 1 + UNSTABLE, (how, h, e, r)


@pytest.mark.parametrize("b_c", VIOLATING_ADMITTANCE)
def test_conjugate_match_destabilises_violating_admittance_coupling(b_c):
    def pf(x):
        return admittance_G(x, M0, B0, T0, KP0, KI0, math.inf, b_c)

    r_fast, (h, e), x = constructive_destabilise(adm_loop(b_c), pf, T0, "g")
    P, M = adm_loop(b_c)(h, e)
    assert radius_exact(P, M) > 1 + UNSTABLE
    q = complex(unstable_root(P, M))
    assert abs(abs(np.angle(q)) - 2 * x) < 0.05 * 2 * x + 1e-3


@pytest.mark.parametrize("which", ["impedance", "admittance"])
def test_same_search_cannot_destabilise_satisfying_coupling(which):
    """The search that breaks the violating couplings finds nothing against the others.

    The others: the couplings that satisfy (12)/(21).
    """
    loop = (
        imp_loop(0.9 * STIFF.k_c_max, STIFF.b_c)
        if which == "impedance"
        else adm_loop(1.1 * ADM_DESIGN.b_c_min)
    )
    (h, e), r, how = search_destabilising(loop, seed=6)
    assert how == "differential evolution"  # the random stage found nothing
    assert r <= 1 + TOL
