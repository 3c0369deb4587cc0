"""Exceptions of hsrdyna.

Two kinds, which every front end maps the same way (the command line: exit 2 and exit 3):

* :class:`ConfigError` (a ``ValueError``): input the user can fix — an unknown
  key, a wrong type or unit, a value out of range, a case the model cannot resolve;
* :class:`SolverError` (a ``RuntimeError``): the run itself failed — a Newton step that does not
  converge, a wheel that leaves the mesh, a state that is no longer finite. The message says
  where (time, position) and why.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "ConfigTypeError",
    "SolverError",
    "ConvergenceError",
    "MeshError",
    "NonFiniteError",
    "ImplausibleResultWarning",
]


class ConfigError(ValueError):
    """A configuration value is unknown, of the wrong type, out of range or inconsistent."""


class ConfigTypeError(ConfigError, TypeError):
    """A Python argument of the wrong type (a list for a mapping, a bool or str for a number).

    Both a :class:`ConfigError` (the command line exits 2) and a ``TypeError``.
    """


class SolverError(RuntimeError):
    """The time integration (or the static equilibrium) failed; the message says where."""


class ConvergenceError(SolverError):
    """A Newton-Raphson iteration did not converge; the message says where and why."""


class MeshError(SolverError):
    """A wheel left the rail mesh (the mesh or window is too short for the run)."""


class NonFiniteError(SolverError):
    """The state became NaN or infinite; the message says when and where."""


class ImplausibleResultWarning(UserWarning):
    """A solved case looks like an input mistake (e.g. a DAF above 20: an amplitude in the
    wrong unit); the run's result stands, the warning says what to check."""
