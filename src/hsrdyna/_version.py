"""The installed version of hsrdyna (``hsrdyna.__version__``), in a module of its own so that
the modules that record it in their outputs need not import the package's front door."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]

try:
    __version__ = version("hsrdyna")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"
