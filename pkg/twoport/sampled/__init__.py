"""The true sampled-data loop: continuous device, sampled controller, exact zero-order hold.

The paper's analysis replaces the zero-order hold by ``(z + 1)/(2 z)`` (5)
and the device (and, implicitly, the operator) by discrete Tustin models
(4).  This package builds the loop those formulas approximate and asks
whether the bounds (12) and (21) still guarantee its stability.

The loop
--------
*Plant (continuous).*  The device of (3), ``m dv/dt + b v = F_h - F_d``,
gripped by a passive operator: a hand mass ``m_h`` rigidly attached to the
handle (it adds to ``m``), a damper ``b_h`` and a spring ``k_h`` from the
handle to a fixed hand anchor.  ``x`` is the handle position measured from
the anchor, so the operator's force on the device is
``F_h = -(m_h dv/dt + b_h v + k_h x)``.  ``m_h = b_h = k_h = 0`` is no
contact.  With ``M = m + m_h`` and ``B = b + b_h``::

    dx/dt = v,     M dv/dt = -B v - k_h x - F_d(t).

*Hold (exact).*  ``F_d(t) = u[k]`` on ``[kT, (k+1)T)``.  The plant is
discretised *exactly* (the ZOH equivalent, from ``expm`` of the augmented
matrix ``[[A, B_u], [0, 0]] T``), so the sampled model is exact, not an
approximation of the continuous one.

*Sampling.*  At ``t = kT`` the controller reads ``x(kT)``, ``v(kT)`` and the
operator force ``F_h(kT^-)`` (the force sensor's reading just before the new
command takes effect; with ``m_h > 0`` the force jumps with the command).

*Controller (discrete, period T).*

- impedance display (Section III.A): the spring-damper coupling (8),
  ``F_d = (b_c + k_c T/(z - 1)) (v_d - v_e)``: the spring extension
  ``s[k+1] = s[k] + T (v_d[k] - v_e[k])`` (rectangular rule), force
  ``k_c s[k] + b_c (v_d[k] - v_e[k])``.  ``sensing='position'`` instead
  renders Colgate and Schenkel's wall ``K x[k] + B (x[k] - x[k-1])/T`` from
  the sampled *position* (spring ``k_c`` on the exact position, damper
  ``b_c`` on the backward difference); only the free and rigid environments.
- admittance display (Section III.B): the PI velocity loop (13) with
  ``K_PI = K_p + K_i T/(z - 1)`` (the library's reading, erratum E2),
  ``F_d = K_PI (v_d - v_com)``, and the mass-damper coupling (17),
  ``Y_cA = 1/b_c + T/(m_c (z - 1))``, which shunts the node
  ``v_com = v_e`` (this is what (18) says: ``F_e = F_meas - Z_cA v_e``).

*Environments (discrete, passive).*  ``free`` (``F_e = 0``), ``rigid``
(``v_e = 0``: the coupling is tied to a fixed point), ``wall``
(``Z_e = B_e + K_e (T/2)(z + 1)/(z - 1)``, a spring-damper integrated by
the trapezoidal rule, passive for every ``K_e, B_e >= 0``; it equals the
rectangular rule of (8) with damping ``B_e + K_e T/2``), and ``mass``, an
admittance-type environment (a virtual mass, ``Y_e = (T/(2 m_e))(z + 1)/(z - 1)``,
trapezoidal, lossless).

*Computational delay.*  ``delay=0``: the sample taken at ``kT`` produces
the force held on ``[kT, (k+1)T)`` (instantaneous computation).  This is
the loop the paper models: the exact hold has the same linear phase
``-w T/2`` as (5), which is a half-sample delay; the models differ in
magnitude (``sin(x)/x`` against ``cos(x)``, ``x = w T/2``) and in the
device model.  ``delay=N`` (up to 10): the force computed at ``kT`` is held
on ``[(k+N)T, (k+N+1)T)`` (``N`` samples of computation time, a delay line
in the state), a loop the paper does not model.

*Any linear device.*  Both interfaces take ``device=`` (a
:class:`twoport.general.Device`, transfer function or state space, strictly
proper; ``m = b = None``): the plant is then the device's state space
gripped by the operator (:func:`~twoport.sampled.plant.device_continuous_plant`),
under the same exact hold, and everything below (poles, worst case, limits,
the atlas) is computed for it by the same code.  ``velocity=
'backward_difference'``: the controller differentiates the sampled position
(an encoder, :mod:`twoport.general.sensing`) instead of reading the
velocity; :mod:`~twoport.sampled.devices` has the device-first calls that
:mod:`twoport.general` re-exports, and the encoder's quantisation as an
input of the loop (:func:`~twoport.sampled.devices.simulate_quantised`).

Closed loop and structural equilibria
-------------------------------------
:func:`closed_loop_matrix` stacks the exact plant, the held force, the
delay register and the controller (whose state-space matrices are obtained
from the controller's own difference equations by linearity) into one
matrix ``Phi`` with ``xi[k+1] = Phi xi[k]``.  Its eigenvalues are the
closed-loop poles.  The velocity-integrating coupling (8) and the PI
integrator keep their own position estimate, independent of the handle
position, so with a grounded operator (``k_h > 0``) the loop has a *line of
equilibria* (the static force can split between the hand spring and the
coupling spring in many ways): an eigenvalue exactly at ``z = 1`` for every
parameter value, as has the handle position when nothing acts on it.
These equilibria are not instabilities; :func:`closed_loop_poles` sets
them aside (eigenvalues within 1e-10 of 1; their rounding error is below
1e-13, the nearest genuine poles are orders of magnitude farther) and
reports the spectral radius of the remaining poles.  ``radius < 1``: every
trajectory converges (to an equilibrium).  When the handle position is a
pure output (no hand spring, and a controller that does not read it) it is
left out, so that a steady drift is not taken for an instability.

``model='paper'`` builds the same loop as the paper models it: device and
operator by Tustin's rule (4) (i.e. the operator as the passive discrete
one-port ``Z_h(z)``), the hold by (5).  Comparing the two models on the same
termination separates the effect of the approximations from everything else.

Worst case and limits
---------------------
:func:`worst_termination` searches a :class:`TerminationFamily` (grips and
environments) for the least stable termination: a grid, then Nelder-Mead,
minimising the smallest damping ratio of the closed-loop poles (a search,
not a proof), or every member of a finite :class:`TerminationSet`.
:func:`max_stable_k_c` and :func:`min_stable_b_c` bisect on
that worst case for the stability limit of the coupling, to compare with
:func:`twoport.design_impedance` and :func:`twoport.design_admittance`.

Energy and the passivity observer
---------------------------------
Along every simulation (:func:`simulate_loop`) the energy flows are computed
exactly: the stored mechanical energy ``W = M v^2/2 + k_h x^2/2``, the
dissipation ``(b + b_h) int v^2 dt`` (Van Loan's block exponential), the
energy delivered by the handle to the actuator, ``int F_d v dt =
sum u[k] (x[k+1] - x[k])`` (exact, because ``F_d`` is held), and the energy
the operator puts into the device port, ``E_port = int F_h v dt``.  The
passivity observer of Hannaford and Ryu (2002) is the sampled estimate
``po[n] = T sum_{k <= n} F_h[k] v[k]``, with the same sign (energy into the
interface from the operator): for a passive interface started at rest it
cannot fall below zero; a growing negative ``po`` is energy the interface
generates.

Modules
-------
The order in which they may import each other is ``ORDER`` of
``tests/test_layering.py`` (written once, there).  ``terminations``
(:class:`Human`, :class:`Environment`), ``interfaces``
(:class:`ImpedanceInterface`, :class:`AdmittanceInterface`, the argument
checks), ``plant`` (the continuous plant and its one exact ZOH
discretisation, and the paper's Tustin model), ``controllers`` (the
difference equations), ``loop`` (the closed-loop matrix and its poles),
``timeseries`` (simulation, passivity observer, the growth-rate fit),
``passivity_control`` (Hannaford and Ryu's observer and controller, per sample),
``search`` (worst termination, stability limits) and ``devices`` (the
device-first calls of :mod:`twoport.general`).
"""

from . import controllers, interfaces, loop, plant, search, terminations, timeseries
from . import passivity_control
from . import devices  # noqa: F401  (device-first calls; twoport.general re-exports them)
from .terminations import *  # noqa: F401,F403
from .interfaces import *  # noqa: F401,F403
from .plant import *  # noqa: F401,F403
from .controllers import *  # noqa: F401,F403
from .loop import *  # noqa: F401,F403
from .timeseries import *  # noqa: F401,F403
from .passivity_control import *  # noqa: F401,F403
from .search import *  # noqa: F401,F403

__all__ = (
    terminations.__all__
    + interfaces.__all__
    + plant.__all__
    + controllers.__all__
    + loop.__all__
    + timeseries.__all__
    + passivity_control.__all__
    + search.__all__
)
