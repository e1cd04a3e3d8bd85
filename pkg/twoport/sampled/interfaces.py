"""The two sampled haptic interfaces (device + display + coupling) and the loop's argument checks,
written once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate as check
from .terminations import Environment, Human

__all__ = ["ImpedanceInterface", "AdmittanceInterface"]


@dataclass(frozen=True)
class ImpedanceInterface:
    """Impedance display (3) + spring-damper coupling (8), sampled at ``T``.

    ``sensing='velocity'`` (default) is the paper's coupling (8) driven by
    the sampled velocity; ``sensing='position'`` is Colgate and Schenkel's
    wall ``k_c x[k] + b_c (x[k] - x[k-1])/T`` (free or rigid environment only).
    """

    m: float
    b: float
    T: float
    k_c: float
    b_c: float
    sensing: str = "velocity"

    def __post_init__(self):
        object.__setattr__(self, "m", check.positive("m", self.m, "kg"))
        object.__setattr__(self, "b", check.nonnegative("b", self.b, "N s/m"))
        object.__setattr__(self, "T", check.positive("T", self.T, "s"))
        object.__setattr__(self, "k_c", check.nonnegative("k_c", self.k_c, "N/m"))
        if self.sensing not in ("velocity", "position"):
            raise ValueError(f"sensing must be 'velocity' or 'position', got {self.sensing!r}")
        if self.sensing == "velocity":
            object.__setattr__(self, "b_c", check.positive("b_c", self.b_c, "N s/m"))
        else:
            object.__setattr__(self, "b_c", check.nonnegative("b_c", self.b_c, "N s/m"))

    display = "impedance"


@dataclass(frozen=True)
class AdmittanceInterface:
    """Admittance display (13) + mass-damper coupling (17), sampled at ``T``; ``m_c = inf`` is a
    pure damper."""

    m: float
    b: float
    T: float
    K_p: float
    K_i: float
    m_c: float
    b_c: float

    def __post_init__(self):
        object.__setattr__(self, "m", check.positive("m", self.m, "kg"))
        object.__setattr__(self, "b", check.nonnegative("b", self.b, "N s/m"))
        object.__setattr__(self, "T", check.positive("T", self.T, "s"))
        object.__setattr__(self, "K_p", check.nonnegative("K_p", self.K_p, "N s/m"))
        object.__setattr__(self, "K_i", check.nonnegative("K_i", self.K_i, "N/m"))
        object.__setattr__(self, "m_c", check.positive_or_inf("m_c", self.m_c, "kg"))
        object.__setattr__(self, "b_c", check.positive("b_c", self.b_c, "N s/m"))

    display = "admittance"


#: The two models of the loop: the true sampled-data loop and the paper's (Tustin device, hold (5)).
MODELS = ("exact", "paper")


def check_iface(iface):
    """``iface`` must be one of the two interfaces."""
    if not isinstance(iface, (ImpedanceInterface, AdmittanceInterface)):
        raise ValueError(
            f"iface must be an ImpedanceInterface or AdmittanceInterface, "
            f"got {type(iface).__name__}"
        )


def check_env(iface, env):
    """``env`` must be an :class:`Environment` the interface can render."""
    if not isinstance(env, Environment):
        raise ValueError(f"env must be an Environment, got {type(env).__name__}")
    if (
        isinstance(iface, ImpedanceInterface)
        and iface.sensing == "position"
        and env.kind not in ("free", "rigid")
    ):
        raise ValueError(
            "sensing='position' (Colgate-Schenkel wall) supports only the 'free' "
            "and 'rigid' environments"
        )


def check_human(human):
    """``human`` must be a :class:`Human`."""
    if not isinstance(human, Human):
        raise ValueError(f"human must be a Human, got {type(human).__name__}")


def check_delay(delay) -> int:
    """``delay`` must be 0 or 1 samples; returned as int."""
    if isinstance(delay, (bool, np.bool_)) or delay not in (0, 1):
        raise ValueError(f"delay must be 0 or 1 (samples of computational delay), got {delay!r}")
    return int(delay)


def check_model(model) -> str:
    """``model`` must be one of :data:`MODELS`."""
    if model not in MODELS:
        raise ValueError(
            f"model must be 'exact' (true sampled-data loop) or 'paper' "
            f"(Tustin + (5)), got {model!r}"
        )
    return model


def check_loop(iface, human, env, delay=0, model="exact"):
    """The checks every function of one termination makes; returns ``(delay, model)`` normalised."""
    check_iface(iface)
    check_human(human)
    check_env(iface, env)
    return check_delay(delay), check_model(model)
