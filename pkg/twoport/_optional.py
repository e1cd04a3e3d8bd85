"""Optional dependencies, reported one way.

The core needs numpy only; the wings need more (the worst-case search of
:mod:`twoport.sampled` scipy, :mod:`twoport.figures` matplotlib and
schemdraw, the toy pymunk and pygame).  A wing asks for each with
:func:`require`, so a missing package is always the same
:class:`ImportError`, naming the wing, the package and the command that
installs it: :class:`MissingExtra`, which the command lines (``python -m
twoport``, ``python -m twoport.toy``) print as that one line with exit code 2.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["MissingExtra", "require"]


class MissingExtra(ImportError):
    """An optional package is missing (or unsupported); the message is one line saying what to
    install.

    A subclass of :class:`ImportError` (``except ImportError`` still catches it), so that a
    command line can tell it from an ImportError raised inside an installed package, which is a
    broken install, not a missing extra.
    """


def require(module: str, by: str, extra: str | None = None) -> ModuleType:
    """Import ``module`` for the wing ``by``, or raise ImportError saying how to install it.

    Parameters
    ----------
    module : str
        Dotted module name, e.g. ``'matplotlib.figure'``; its top-level
        package is the distribution to install (true of every optional
        dependency of twoport).
    by : str
        The part of twoport that needs it, e.g. ``'twoport.figures'``.
    extra : str, optional
        The extra of ``pyproject.toml`` that installs it (``'figures'``,
        ``'toy'``, ...); ``None`` for a dependency of the core package.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtra
        (an :class:`ImportError`) ``"<by> needs <package>: pip install 'twoport[<extra>]'"`` (or
        ``pip install <package>`` without an extra) when ``module`` or its
        package is not installed.  An ImportError raised *inside* an
        installed package (a missing dependency of the dependency, a broken
        install) propagates unchanged: it is not the missing optional
        package and must not be reported as one.
    """
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        parts = module.split(".")
        if exc.name not in {".".join(parts[:k]) for k in range(1, len(parts) + 1)}:
            raise
        package = parts[0]
        hint = f"pip install 'twoport[{extra}]'" if extra else f"pip install {package}"
        raise MissingExtra(f"{by} needs {package}: {hint}", name=package) from exc
