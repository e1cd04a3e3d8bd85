"""The pymunk toy: push a simulated haptic device against virtual walls through the paper's
couplings.

One folder, one step per file; which may import which is written once, in ``ORDER`` of
``tests/test_layering.py``:

``chipmunk``
    pymunk, imported through :func:`~twoport.toy.chipmunk.checked_pymunk`
    (its private C module checked once: one line naming the supported
    versions otherwise), and its C functions, called directly (the engine's
    per-period access);
``scene``
    the room's walls, the grips (:data:`GRIPS`, the exact loop's
    :class:`~twoport.sampled.Human`) and their force (:func:`grip_force`),
    the penalty wall's exact counterpart (:func:`penalty_wall`, active for
    ``b_w < k_w T/2``: :func:`wall_is_active`),
    :class:`Scenario` (one run as plain data) and :func:`push_scenario`, the
    hand's step per frame and the bound's coupling (shared by the window and
    the notebook toy);
``engine``
    :class:`Engine`, the one loop: the device and the grip integrated
    exactly (the exact hold of :mod:`twoport.sampled`), the controller of
    :func:`twoport.sampled.controllers.step` every ``T`` with a true
    zero-order hold, the god-object or penalty proxy against pymunk's walls,
    the energy meter at the continuous device's port;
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
``session``
    :class:`~twoport.toy.session.Session`, the one interactive session
    behind the window and the notebook toy (verdicts, parameters, the hand's
    step, reset, the run's length when ``T`` changes);
``recording``
    a window session as a JSON file (scenario, frame rate, actions per frame);
``panels``, ``sound``
    the window's panels (strip chart, force-penetration, contact inset, map)
    and its optional sound of the force;
``window``
    the pygame window (``python -m twoport.toy``);
``replay``
    a recording replayed headless (``python -m twoport.toy --replay FILE``);
``widget``
    :func:`notebook_toy`, the toy inside a running notebook (Binder, Colab, a
    remote JupyterLab): an anywidget canvas (front end ``data/widget.js``)
    where the mouse is the hand and :class:`ToySession` steps the engine;
``figure_files``
    the chapter's figures (the push animation, the window screenshot),
    written by ``python -m twoport figures``.

pymunk is imported at call time (``pip install 'twoport[toy]'``); matplotlib
only by ``plots``, pygame only by ``window``, anywidget only by
:func:`notebook_toy` (``pip install 'twoport[notebook]'``).
"""

# plots (matplotlib) and window (pygame) are imported by name, not here.
from . import engine, exact_line, line, pop_through, scene, trace, verdict
from .scene import *  # noqa: F401,F403
from .engine import *  # noqa: F401,F403
from .verdict import *  # noqa: F401,F403
from .trace import *  # noqa: F401,F403
from .line import *  # noqa: F401,F403
from .exact_line import *  # noqa: F401,F403
from .pop_through import *  # noqa: F401,F403
from .widget import ToySession, notebook_toy  # its protocol's names stay in twoport.toy.widget

__all__ = (
    scene.__all__
    + engine.__all__
    + verdict.__all__
    + trace.__all__
    + line.__all__
    + exact_line.__all__
    + pop_through.__all__
    + ["ToySession", "notebook_toy"]
)
