"""The verification checks: each compares the code with an independent reference. One module
per subject (:mod:`~hsrdyna.verification.beam_checks`,
:mod:`~hsrdyna.verification.vehicle_checks`, :mod:`~hsrdyna.verification.solver_checks`,
:mod:`~hsrdyna.verification.track_checks`); their names are re-exported here.

Every check is a pure function of the configuration (or of a table of solver runs) that returns
a small frozen dataclass: the numbers as tables (:class:`pandas.DataFrame`), the tolerance and
the pass flag, plus the curves a figure of that check draws. Nothing here draws or writes;
:mod:`hsrdyna.verification.report` renders these results.

* :func:`winkler_check`: static rail deflection, Hermite FE (:mod:`hsrdyna.physics.track`) vs the
  Winkler closed form;
* :func:`moving_load_check`: constant moving load, residue solution vs Frýba's closed form
  and the Fourier integral; the critical-speed formula;
* :func:`receptance_check`: moving harmonic-load receptance, Omega -> 0 limit and the
  convergence of the Fourier integral;
* :func:`vehicle_check`: vehicle eigenfrequencies on rigid supports, code vs
  :func:`hand_eigenfrequencies`;
* :func:`td_fd_check`: time domain vs frequency domain, from the table of
  :func:`hsrdyna.verification.time_domain.td_fd_setting`;
* :func:`comparison_check` and :func:`bound_check`: the DAF convergence and window tables
  (:mod:`hsrdyna.verification.tables`);
* :func:`tracks_check`: the real-track kinds (random profile, dipped joint, wheel flat):
  convergence in dt and mesh; the dipped joint against the British Rail P2 formula with the
  track mapped to :func:`track_point_model`; the wheel flat against speed.
"""

from __future__ import annotations

from hsrdyna.verification.beam_checks import *  # noqa: F403
from hsrdyna.verification.beam_checks import __all__ as _beam
from hsrdyna.verification.solver_checks import *  # noqa: F403
from hsrdyna.verification.solver_checks import __all__ as _solver
from hsrdyna.verification.track_checks import *  # noqa: F403
from hsrdyna.verification.track_checks import __all__ as _track
from hsrdyna.verification.vehicle_checks import *  # noqa: F403
from hsrdyna.verification.vehicle_checks import __all__ as _vehicle

__all__ = [*_beam, *_vehicle, *_solver, *_track]
