"""Exceptions of the solver (configuration errors are :class:`hsrdyna.config.ConfigError`)."""

from __future__ import annotations

__all__ = ["ConvergenceError", "MeshError"]


class ConvergenceError(RuntimeError):
    """A Newton-Raphson iteration did not converge; the message says where and why."""


class MeshError(RuntimeError):
    """A wheel left the rail mesh (the mesh or window is too short for the run)."""
