"""Smoke test: the package imports and exposes the paper's names."""
import twoport


def test_public_names_exist():
    for name in ["Z_dI", "ZOH", "Z_cI", "bound_12", "Z_dA", "T_track", "Z_cA", "bound_21",
                 "design_impedance", "design_admittance", "llewellyn_eta", "z2h", "h2g"]:
        assert callable(getattr(twoport, name)), name
