"""The steady state: closed-form beam solutions (:mod:`~hsrdyna.steady.analytic`) and the
coupled frequency-domain steady state of the vehicle on the track
(:mod:`~hsrdyna.steady.coupled`). The names of the former ``hsrdyna.steady`` module are
re-exported here."""

from __future__ import annotations

from hsrdyna.steady.analytic import *  # noqa: F403
from hsrdyna.steady.analytic import __all__ as _analytic_all
from hsrdyna.steady.coupled import *  # noqa: F403
from hsrdyna.steady.coupled import __all__ as _coupled_all

__all__ = [*_analytic_all, *_coupled_all]
