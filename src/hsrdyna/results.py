"""Deprecated import path (kept for one release): use :mod:`hsrdyna.outputs.dataset`."""

from __future__ import annotations

from hsrdyna.outputs.dataset import *  # noqa: F403
from hsrdyna.outputs.dataset import __all__  # noqa: F401
