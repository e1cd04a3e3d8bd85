"""The true loop's stability atlas: the worst-case margin over a grid of couplings, on Dask.

The bound (12) gives the admissible couplings of the impedance display in
closed form; the true sampled-data loop (:mod:`twoport.sampled`) has none,
and its region is what a designer needs.  An atlas is that region computed:
at every point of a grid of couplings, :func:`twoport.sampled.worst_termination`
searches a passive :class:`~twoport.sampled.TerminationFamily` for the least
stable termination, and the atlas keeps its margin (the spectral radius of
the closed-loop poles, ``radius < 1`` stable; the smallest damping ratio
``zeta``; the growth rate ``log(radius)/T``) and the termination itself.

Grids
-----
:func:`impedance_atlas` maps the plane ``(k_c, b_c)`` of the spring-damper
coupling (8), :func:`admittance_atlas` the plane ``(m_c, b_c)`` of the
mass-damper coupling (17).  Every other parameter (``m``, ``b``, ``T``, the
PI gains, the termination family, the delay) is a number or a sequence that
sweeps it: the atlas is one array per field over the product of the axes
(:attr:`AtlasSpec.shape`, axes in :data:`AXES` order).

Chunks and where they run
-------------------------
The cells, in C order, are cut into chunks of ``chunk`` cells;
:func:`compute_chunk` is a pure function of ``(spec, index)``.
:func:`run_atlas` computes the chunks not yet on disk: serially in the
caller (no Dask), on an embedded ``dask.distributed.LocalCluster`` (one
single-threaded process per CPU that dask counts, ``dask.system.CPU_COUNT``,
the default), or on an existing cluster (``scheduler=ADDRESS`` or a
``dask.distributed.Client``).  Ctrl-C or SIGTERM stops a run cleanly
(:class:`Interrupted`): the finished chunks stay in the store and the same
call resumes.  Dask is an optional extra (``pip install
'twoport[atlas]'``), imported only when a parallel run starts.  The driver
alone writes to disk, so remote workers need no shared filesystem.

Store
-----
:mod:`twoport.atlas.store`: a folder of one ``.npz`` per finished chunk,
written atomically, named by the SHA-256 of the parameters, each chunk with a
checksum, locked while a run writes it; a rerun resumes, a store of other
parameters or a folder that is not a store is refused with nothing deleted.
:meth:`Atlas.to_xarray` gives labelled arrays (xarray optional).  The finished atlas is one
byte-stable ``.npz`` (:func:`save_atlas`, :func:`load_atlas`).  The CLI is
``python -m twoport atlas impedance|admittance ...``.

Modules, in the order of their imports: ``grid`` (the parameters, the
chunks, the hash), ``compute`` (a cell, a chunk), ``store`` (disk),
``run`` (scheduling, the progress bar).
"""

from . import compute, grid, run, store
from .grid import *  # noqa: F401,F403
from .compute import *  # noqa: F401,F403
from .store import *  # noqa: F401,F403
from .run import *  # noqa: F401,F403
from .grid import AXES  # noqa: F401  (the axis order of each display)

__all__ = grid.__all__ + compute.__all__ + store.__all__ + run.__all__ + ["AXES"]
