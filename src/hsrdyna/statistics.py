"""Deprecated import path (kept for one release): use :mod:`hsrdyna.outputs.daf`."""

from __future__ import annotations

from hsrdyna.outputs.daf import *  # noqa: F403
from hsrdyna.outputs.daf import __all__  # noqa: F401
