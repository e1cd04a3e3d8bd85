"""The pymunk toy: push a simulated haptic device against virtual walls through the paper's
couplings.

One folder, one step per file (each imports only from those before it):

``scene``
    the room's walls, the grips (:data:`GRIPS`, the exact loop's
    :class:`~twoport.sampled.Human`), :class:`Scenario` (one run as plain
    data) and :func:`push_scenario`;
``engine``
    :class:`Engine`, the one pymunk loop: the device and the grip in pymunk,
    the controller every ``T`` with a true zero-order hold, the god-object
    or penalty proxy, the exact energy meter;
``verdict``
    :func:`judge` (stable, saturated, diverged, undetermined) and
    :func:`library_verdict` (the bound (12)/(21) and the exact sampled-data
    loop of :mod:`twoport.sampled` for the same grip and wall);
``trace``
    :func:`run` ``(scenario) -> Trace`` headless, :func:`contact_run`;
``line``
    the push along one line: the bound's couplings, the exact contact poles
    (from :func:`twoport.sampled.closed_loop_poles`), thresholds, the
    rendered stiffness;
``exact_line``
    :func:`line_trace`, the same push computed on the exact sampled-data loop
    (no pymunk: matrix exponentials), the engine of the book's in-page toy,
    whose JavaScript twin (``book/_static/twoport_toy.js``) the browser test
    holds equal to it; :func:`stability_map` for its design map;
``plots``
    matplotlib figures and the chapter's animation;
``pop_through``
    :func:`pop_through_scenario`: a penalty wall lets the proxy pop through
    the thin slanted wall, the god-object does not;
``coupling_map``
    the window's map of couplings: the true loop's stable region for the
    grip and wall, the bound's region, Colgate and Schenkel's limit;
``recording``
    a window session as a JSON file (scenario, frame rate, actions per frame);
``panels``, ``sound``
    the window's panels (strip chart, force-penetration, contact inset, map)
    and its optional sound of the force;
``window``
    the pygame window (``python -m twoport.toy``);
``replay``
    a recording replayed headless (``python -m twoport.toy --replay FILE``);
``figure_files``
    the chapter's figures (the push animation, the window screenshot),
    written by ``python -m twoport figures``.

pymunk is imported at call time (``pip install 'twoport[toy]'``); matplotlib
only by ``plots``, pygame only by ``window``.
"""

from .engine import Engine, grip_force
from .exact_line import MAX_SAMPLES, line_trace, stability_map
from .line import (
    BoundCoupling,
    contact_growth_rate,
    contact_poles,
    couplings_at_fractions,
    expected_contact_stiffness,
    instability_threshold,
    released_hand_rigid_limit,
)
from .scene import (
    GRIPS,
    MAX_PERIODS,
    MAX_SUBSTEPS,
    PROXY_RADIUS,
    PUSH_FACE_X,
    ROOM,
    V_MAX,
    WALLS,
    Scenario,
    contact_stiffness,
    push_scenario,
)
from .pop_through import pop_through_scenario, slant_side
from .trace import Trace, contact_run, run
from .verdict import SETTLE_SPEED, VERDICTS, LibraryVerdict, judge, library_verdict

__all__ = [
    "GRIPS",
    "MAX_PERIODS",
    "MAX_SUBSTEPS",
    "PROXY_RADIUS",
    "PUSH_FACE_X",
    "ROOM",
    "V_MAX",
    "WALLS",
    "Scenario",
    "push_scenario",
    "contact_stiffness",
    "Engine",
    "grip_force",
    "VERDICTS",
    "SETTLE_SPEED",
    "judge",
    "LibraryVerdict",
    "library_verdict",
    "Trace",
    "run",
    "contact_run",
    "pop_through_scenario",
    "slant_side",
    "BoundCoupling",
    "couplings_at_fractions",
    "contact_poles",
    "released_hand_rigid_limit",
    "expected_contact_stiffness",
    "contact_growth_rate",
    "instability_threshold",
    # the in-page toy's engine: the exact loop of a push along a line
    "line_trace",
    "stability_map",
    "MAX_SAMPLES",
]
