"""The steady state: closed-form beam solutions (:mod:`~hsrdyna.steady.analytic`) and the
coupled frequency-domain steady state of the vehicle on the track. The names of the former
``hsrdyna.steady`` module are re-exported here."""

from __future__ import annotations

from hsrdyna.steady.analytic import *  # noqa: F403
from hsrdyna.steady.analytic import __all__ as _analytic_all

__all__ = list(_analytic_all)
