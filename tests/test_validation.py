"""Parameter validation: every public function with physical parameters rejects bad input
with a ValueError that names the parameter and its valid range.

Valid ranges (SI): m, T in (0, inf); b, k_c, K_p, K_i, K in [0, inf); b_c in
[0, inf) for the spring-damper (8) and (0, inf) for the mass-damper (17);
m_c in (0, inf] (inf = pure damper); b in (0, inf) for the Nyquist limit of
(21); B finite; w in the open interval (0, pi/T).
"""

import re

import numpy as np
import pytest

import twoport as tp

T = 1e-3
W = np.array([1.0, 10.0, 100.0])
Z = np.exp(1j * W * T)
S = 1j * W

DEV = dict(m=0.1, b=1.0, T=T)
PI = dict(K_p=20.0, K_i=500.0)
SD = dict(k_c=5000.0, b_c=8.0)  # spring-damper (8)
MD = dict(m_c=0.5, b_c=3.0)  # mass-damper (17)

#: name -> (function, valid keyword arguments, {parameter: kind})
POS, NONNEG, POS_INF, FINITE, WBAND = "(0, inf)", "[0, inf)", "(0, inf]", "finite", "(0, pi/T)"
DEV_K = {"m": POS, "b": NONNEG, "T": POS}  # the kinds of DEV's, PI's and SD's parameters
PI_K = {"K_p": NONNEG, "K_i": NONNEG}
SD_K = {"k_c": NONNEG, "b_c": NONNEG}
FUNCS = {
    "w_grid": (tp.w_grid, dict(T=T, n=10, w_min=1.0), {"T": POS, "w_min": WBAND}),
    "z_of_w": (tp.z_of_w, dict(w=W, T=T), {"T": POS}),
    "tustin": (tp.tustin, dict(z=Z, T=T), {"T": POS}),
    "rectangular": (tp.rectangular, dict(z=Z, T=T), {"T": POS}),
    "zoh_exact": (tp.zoh_exact, dict(w=W, T=T), {"T": POS}),
    "Y_d_continuous": (tp.Y_d_continuous, dict(s=S, m=0.1, b=1.0), {"m": POS, "b": NONNEG}),
    "Y_dI": (tp.Y_dI, dict(z=Z, **DEV), DEV_K),
    "Z_dI": (tp.Z_dI, dict(z=Z, **DEV), DEV_K),
    "impedance_display_hybrid": (
        tp.impedance_display_hybrid,
        dict(w=W, **DEV),
        DEV_K,
    ),
    "device_tf": (tp.device_tf, dict(**DEV), DEV_K),
    "Z_cI": (tp.Z_cI, dict(z=Z, T=T, **SD), {**SD_K, "T": POS}),
    "coupling_conductance": (
        tp.coupling_conductance,
        dict(w=W, T=T, **SD),
        {**SD_K, "T": POS},
    ),
    "impedance_interface_hybrid": (
        tp.impedance_interface_hybrid,
        dict(w=W, **DEV, **SD),
        {**DEV_K, **SD_K},
    ),
    "conditions_10_11": (
        tp.conditions_10_11,
        dict(w=W, **DEV, **SD),
        {**DEV_K, **SD_K},
    ),
    "bound_12": (tp.bound_12, dict(w=W, **DEV), DEV_K),
    "bound_12_closed_form": (
        tp.bound_12_closed_form,
        dict(w=W, b=1.0, T=T),
        {"b": NONNEG, "T": POS},
    ),
    "K_PI": (tp.K_PI, dict(z=Z, T=T, **PI), {**PI_K, "T": POS}),
    "T_track": (
        tp.T_track,
        dict(z=Z, **DEV, **PI),
        {**DEV_K, **PI_K},
    ),
    "Z_dA": (
        tp.Z_dA,
        dict(z=Z, **DEV, **PI),
        {**DEV_K, **PI_K},
    ),
    "admittance_display_alt_hybrid": (
        tp.admittance_display_alt_hybrid,
        dict(w=W, **DEV, **PI),
        {**DEV_K, **PI_K},
    ),
    "Y_cA": (tp.Y_cA, dict(z=Z, T=T, **MD), {"m_c": POS_INF, "b_c": POS, "T": POS}),
    "Z_cA": (tp.Z_cA, dict(z=Z, T=T, **MD), {"m_c": POS_INF, "b_c": POS, "T": POS}),
    "admittance_interface_alt_hybrid": (
        tp.admittance_interface_alt_hybrid,
        dict(w=W, **DEV, **PI, **MD),
        {**DEV_K, **PI_K, "m_c": POS_INF, "b_c": POS},
    ),
    "conditions_19_20": (
        tp.conditions_19_20,
        dict(w=W, **DEV, **PI, **MD),
        {**DEV_K, **PI_K, "m_c": POS_INF, "b_c": POS},
    ),
    "bound_21": (
        tp.bound_21,
        dict(w=W, **DEV, **PI),
        {**DEV_K, **PI_K},
    ),
    "bound_21_dc_limit": (
        tp.bound_21_dc_limit,
        dict(b=1.0, T=T, **PI),
        {"b": NONNEG, "T": POS, "K_p": NONNEG, "K_i": NONNEG},
    ),
    "bound_21_nyquist_limit": (
        tp.bound_21_nyquist_limit,
        dict(**DEV, **PI),
        {"m": POS, "b": POS, "T": POS, "K_p": NONNEG, "K_i": NONNEG},
    ),
    "inner_loop_poles": (
        tp.inner_loop_poles,
        dict(**DEV, **PI),
        {**DEV_K, **PI_K},
    ),
    "design_impedance": (
        tp.design_impedance,
        dict(**DEV, b_c=8.0),
        {**DEV_K, "b_c": NONNEG},
    ),
    "max_stiffness_coupling": (
        tp.max_stiffness_coupling,
        dict(**DEV),
        DEV_K,
    ),
    "design_admittance": (
        tp.design_admittance,
        dict(**DEV, **PI, m_c=np.inf),
        {**DEV_K, **PI_K, "m_c": POS_INF},
    ),
    "min_impedance_admittance_coupling": (
        tp.min_impedance_admittance_coupling,
        dict(**DEV, **PI, m_c_grid=[0.5]),
        {**DEV_K, **PI_K},
    ),
    "check_impedance": (
        tp.check_impedance,
        dict(**DEV, **SD, n=200),
        {**DEV_K, **SD_K},
    ),
    "check_admittance": (
        tp.check_admittance,
        dict(**DEV, **PI, m_c=np.inf, b_c=4000.0, n=200),
        {**DEV_K, **PI_K, "m_c": POS_INF, "b_c": POS},
    ),
    "impedance_margin_u": (
        tp.impedance_margin_u,
        dict(u=np.array([0.2, 0.5]), b=1.0, T=T, **SD),
        {"b": NONNEG, "k_c": NONNEG, "b_c": NONNEG, "T": POS},
    ),
    "impedance_zwidth": (
        tp.impedance_zwidth,
        dict(w=W, **DEV, **SD),
        {**DEV_K, **SD_K},
    ),
    "admittance_zwidth": (
        tp.admittance_zwidth,
        dict(w=W, **DEV, **PI, **MD),
        {**DEV_K, **PI_K, "m_c": POS_INF, "b_c": POS},
    ),
    "dual_coupling_parameters": (
        tp.dual_coupling_parameters,
        dict(k_c=5000.0, b_c=8.0),
        {"k_c": POS, "b_c": POS},
    ),
    "colgate_schenkel_passive": (
        tp.colgate_schenkel_passive,
        dict(b=1.0, K=500.0, B=0.1, T=T),
        {"b": NONNEG, "K": NONNEG, "B": FINITE, "T": POS},
    ),
    "colgate_schenkel_max_stiffness": (
        tp.colgate_schenkel_max_stiffness,
        dict(b=1.0, T=T, B=0.1),
        {"b": NONNEG, "T": POS, "B": FINITE},
    ),
}

_BAD = {
    POS: [-1.0, 0.0, np.inf, 1e-21, 1e21],
    NONNEG: [-1.0, np.inf, 1e-21, 1e21],
    POS_INF: [-1.0, 0.0, 1e-21, 1e21],
    FINITE: [np.inf, -np.inf, 1e21],
    WBAND: [-1.0, 0.0, np.inf],
}


def _name_re(name):
    """The parameter's name as a whole word (so 'b' does not match 'b_c' and 'K' not 'K_p')."""
    return rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])"


def _range_pattern(name, kind):
    if kind == FINITE:
        return _name_re(name) + r" must be finite"
    # dual_coupling_parameters words it 'k_c and b_c must be in (0, inf)'
    return _name_re(name) + r"( and b_c)? must be in " + re.escape(kind)


def _cases():
    out = []
    for fname, (_, _, params) in FUNCS.items():
        for pname, kind in params.items():
            for bad in _BAD[kind]:
                marks = []
                out.append(
                    pytest.param(fname, pname, kind, bad, marks=marks, id=f"{fname}-{pname}={bad}")
                )
    return out


def _nan_cases():
    out = []
    for fname, (_, _, params) in FUNCS.items():
        for pname in params:
            marks = []
            out.append(pytest.param(fname, pname, marks=marks, id=f"{fname}-{pname}=nan"))
    return out


@pytest.mark.parametrize(
    "fname", [f for f in FUNCS if f not in ("min_impedance_admittance_coupling",)]
)
def test_valid_baseline_arguments_do_not_raise(fname):
    """The baseline arguments used below are valid, so each ValueError is caused by the one bad
    parameter."""
    f, kwargs, _ = FUNCS[fname]
    f(**kwargs)


def test_valid_baseline_min_impedance_admittance_coupling():
    f, kwargs, _ = FUNCS["min_impedance_admittance_coupling"]
    f(**kwargs)


@pytest.mark.parametrize("fname,pname,kind,bad", _cases())
def test_bad_parameter_raises_naming_parameter_and_range(fname, pname, kind, bad):
    f, kwargs, _ = FUNCS[fname]
    with pytest.raises(ValueError, match=_range_pattern(pname, kind)):
        f(**{**kwargs, pname: bad})


@pytest.mark.parametrize("fname,pname", _nan_cases())
def test_nan_parameter_raises_naming_parameter(fname, pname):
    f, kwargs, _ = FUNCS[fname]
    with pytest.raises(ValueError, match=_name_re(pname) + r".*(NaN|nan)"):
        f(**{**kwargs, pname: np.nan})


def test_nan_message_states_the_valid_range():
    missing = []
    for fname, (f, kwargs, params) in FUNCS.items():
        for pname, kind in params.items():
            try:
                f(**{**kwargs, pname: np.nan})
            except ValueError as e:
                if not re.search(_range_pattern(pname, kind), str(e)):
                    missing.append(f"{fname}({pname}=nan): {e}")
            else:
                missing.append(f"{fname}({pname}=nan): no error")
    assert not missing, "\n".join(missing)


# ------------------------------------------------------------- frequencies

W_FUNCS = {
    "z_of_w": lambda w: tp.z_of_w(w, T),
    "coupling_conductance": lambda w: tp.coupling_conductance(w, 5000.0, 8.0, T),
    "impedance_display_hybrid": lambda w: tp.impedance_display_hybrid(w, 0.1, 1.0, T),
    "impedance_interface_hybrid": lambda w: tp.impedance_interface_hybrid(
        w, 0.1, 1.0, T, 5000.0, 8.0
    ),
    "conditions_10_11": lambda w: tp.conditions_10_11(w, 0.1, 1.0, T, 5000.0, 8.0),
    "bound_12": lambda w: tp.bound_12(w, 0.1, 1.0, T),
    "bound_12_closed_form": lambda w: tp.bound_12_closed_form(w, 1.0, T),
    "admittance_display_alt_hybrid": lambda w: tp.admittance_display_alt_hybrid(
        w, 0.1, 1.0, T, 20.0, 500.0
    ),
    "admittance_interface_alt_hybrid": lambda w: tp.admittance_interface_alt_hybrid(
        w, 0.1, 1.0, T, 20.0, 500.0, 0.5, 3.0
    ),
    "conditions_19_20": lambda w: tp.conditions_19_20(w, 0.1, 1.0, T, 20.0, 500.0, 0.5, 3.0),
    "bound_21": lambda w: tp.bound_21(w, 0.1, 1.0, T, 20.0, 500.0),
    "impedance_zwidth": lambda w: tp.impedance_zwidth(w, 0.1, 1.0, T, 5000.0, 8.0),
    "admittance_zwidth": lambda w: tp.admittance_zwidth(w, 0.1, 1.0, T, 20.0, 500.0, 0.5, 3.0),
}
BAD_W = {
    "zero": [0.0],
    "nyquist": [np.pi / T],
    "negative": [-1.0],
    "above_nyquist": [1.5 * np.pi / T],
    "mixed": [1.0, 10.0, 4000.0],
    "nan": [1.0, np.nan],
    "inf": [np.inf],
}


@pytest.mark.parametrize("wname", list(BAD_W))
@pytest.mark.parametrize("fname", list(W_FUNCS))
def test_frequency_outside_open_band_raises(fname, wname):
    with pytest.raises(ValueError, match=r"w must .*\(0, pi/T\)"):
        W_FUNCS[fname](np.array(BAD_W[wname]))


@pytest.mark.parametrize("fname", list(W_FUNCS))
def test_frequency_just_inside_band_is_accepted(fname):
    W_FUNCS[fname](np.array([1e-9, (1 - 1e-12) * np.pi / T]))


def test_zoh_exact_frequency_range():
    with pytest.raises(ValueError, match=r"w must .*>= 0"):
        tp.zoh_exact(np.array([-1.0]), T)
    with pytest.raises(ValueError, match=r"w must .*finite"):
        tp.zoh_exact(np.array([np.nan]), T)
    tp.zoh_exact(np.array([0.0, 10 * np.pi / T]), T)  # the true hold is defined at any w >= 0


# ------------------------------------------------------------- special cases

K0B0 = {
    "Z_cI": lambda: tp.Z_cI(Z, 0.0, 0.0, T),
    "coupling_conductance": lambda: tp.coupling_conductance(W, 0.0, 0.0, T),
    "impedance_interface_hybrid": lambda: tp.impedance_interface_hybrid(W, 0.1, 1.0, T, 0.0, 0.0),
    "conditions_10_11": lambda: tp.conditions_10_11(W, 0.1, 1.0, T, 0.0, 0.0),
    "check_impedance": lambda: tp.check_impedance(0.1, 1.0, T, 0.0, 0.0, n=50),
    "impedance_zwidth": lambda: tp.impedance_zwidth(W, 0.1, 1.0, T, 0.0, 0.0),
}


@pytest.mark.parametrize("fname", list(K0B0))
def test_spring_damper_with_k_c_and_b_c_zero_raises(fname):
    with pytest.raises(ValueError, match=r"k_c and b_c cannot both be 0"):
        K0B0[fname]()


def test_w_grid_arguments():
    for n in (1, 0, -3, 2.5, "10"):
        with pytest.raises(ValueError, match=r"n must be an integer >= 2"):
            tp.w_grid(T, n)
    with pytest.raises(ValueError, match=r"spacing must be one of \('log', 'linear'\)"):
        tp.w_grid(T, 10, spacing="geometric")
    with pytest.raises(ValueError, match=r"w_min must be in \(0, pi/T\)"):
        tp.w_grid(T, 10, w_min=np.pi / T)


def test_poles_of_the_substitutions_raise():
    with pytest.raises(ValueError, match=r"z = -1"):
        tp.tustin(np.array([-1.0 + 0j]), T)
    with pytest.raises(ValueError, match=r"z = -1"):
        tp.Z_dI(np.array([-1.0 + 0j]), 0.1, 1.0, T)
    with pytest.raises(ValueError, match=r"z = 0"):
        tp.ZOH(np.array([0.0 + 0j]))


def test_bound_21_dc_limit_preconditions():
    with pytest.raises(ValueError, match=r"b \+ K_p must be > 0"):
        tp.bound_21_dc_limit(0.0, T, 0.0, 0.0)
    # b + K_p - K_i T <= 0: Re(1/Z_dA) < 0 near DC
    with pytest.raises(ValueError, match=r"b \+ K_p - K_i T must be > 0"):
        tp.bound_21_dc_limit(1.0, T, 0.0, 2000.0)


def test_non_numeric_parameter():
    """Not a number (numeric strings included): a TypeError that is also a ValueError, naming m."""
    for bad in (None, True, 1j, "heavy", "0.1", b"0.1", [0.1], np.array([0.1])):
        with pytest.raises(TypeError, match=r"(?<![A-Za-z0-9_])m must be a real number"):
            tp.Z_dI(Z, bad, 1.0, T)
        with pytest.raises(ValueError):
            tp.Z_dI(Z, bad, 1.0, T)


# ------------------------------------------------------------- two-port algebra


def test_immittance_shape_form_and_finiteness():
    p = np.eye(2, dtype=complex)
    with pytest.raises(ValueError, match=r"shape \(2, 2, \.\.\.\)"):
        tp.z2y(np.ones((3, 2)))
    with pytest.raises(ValueError, match=r"shape \(2, 2, \.\.\.\)"):
        tp.z2y(np.ones(4))
    with pytest.raises(ValueError, match=r"finite"):
        tp.z2h(np.array([[1.0, np.nan], [0.0, 1.0]]))
    with pytest.raises(ValueError, match=r"finite"):
        tp.llewellyn_eta(np.array([[np.inf, 0.0], [0.0, 1.0]]))
    with pytest.raises(ValueError, match=r"src must be one of"):
        tp.convert(p, "s", "z")
    with pytest.raises(ValueError, match=r"dst must be one of"):
        tp.convert(p, "z", "abcd")
    with pytest.raises(ValueError, match=r"form must be one of"):
        tp.TwoPort(p[:, :, None], "s", np.array([1.0]))
    with pytest.raises(ValueError, match=r"form must be one of"):
        tp.input_impedance(p, "t", Z_L=1.0)
    with pytest.raises(ValueError, match=r"exactly one of Z_L or Y_L"):
        tp.input_impedance(p, "z")
    with pytest.raises(ValueError, match=r"exactly one of Z_L or Y_L"):
        tp.input_impedance(p, "z", Z_L=1.0, Y_L=1.0)


def test_singular_conversions_raise():
    singular = np.array([[1.0, 2.0], [2.0, 4.0]], dtype=complex)
    with pytest.raises(ValueError, match=r"determinant"):
        tp.z2y(singular)
    with pytest.raises(ValueError, match=r"p22"):
        tp.z2h(np.array([[1.0, 1.0], [1.0, 0.0]], dtype=complex))
    with pytest.raises(ValueError, match=r"p11"):
        tp.z2g(np.array([[0.0, 1.0], [1.0, 1.0]], dtype=complex))
    with pytest.raises(ValueError, match=r"h21"):
        tp.to_abcd(np.array([[1.0, 1.0], [0.0, 1.0]], dtype=complex), "h")


@pytest.mark.parametrize("bad", [1.0, 2.5, True, np.bool_(True), "3", None, 1, -4])
def test_integer_check_names_the_parameter_and_the_range(bad):
    """The shared integer check (twoport._validate.integer): integers only, bools refused, with
    the lower bound."""
    from twoport import _validate

    with pytest.raises(ValueError, match=r"^substeps must be an integer >= 2, got "):
        _validate.integer("substeps", bad, 2)


@pytest.mark.parametrize("good", [2, 7, np.int64(3), np.int32(2)])
def test_integer_check_returns_a_python_int(good):
    from twoport import _validate

    out = _validate.integer("n", good, 2)
    assert out == good and type(out) is int
