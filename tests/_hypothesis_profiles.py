"""The hypothesis budgets of the property tests, selected by ``TWOPORT_HYPOTHESIS`` (imported by
the test modules as ``from _hypothesis_profiles import PROFILE``).

- ``test`` (the default, ``make test``): 250 examples per property, about 30 s per module on one
  core;
- ``big`` (``make hypothesis``): 6,000 examples per property: over the 20 properties of
  tests/test_properties.py and tests/test_properties_general.py, 120,000 examples.

Both are derandomized (the same examples every run) and keep no database (the tree stays
clean).  ``TWOPORT_HYPOTHESIS_EXAMPLES=N`` overrides the count of the chosen profile (a short
trial of the big run: ``make hypothesis TWOPORT_HYPOTHESIS_EXAMPLES=20``).
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

BUDGETS = {"test": 250, "big": 6000}

_name = os.environ.get("TWOPORT_HYPOTHESIS", "test")
if _name not in BUDGETS:
    raise ValueError(f"TWOPORT_HYPOTHESIS must be one of {sorted(BUDGETS)}, got {_name!r}")
_examples = int(os.environ.get("TWOPORT_HYPOTHESIS_EXAMPLES") or BUDGETS[_name])

PROFILE = settings(
    derandomize=True,
    max_examples=_examples,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
