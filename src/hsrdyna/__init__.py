"""hsrdyna: dynamic wheel-rail forces of a high-speed train on an irregular track."""

from __future__ import annotations

from hsrdyna._version import __version__
from hsrdyna.config.loader import Config, load_config
from hsrdyna.errors import ConfigError

__all__ = ["Config", "ConfigError", "load_config", "simulate", "__version__"]


def __getattr__(name: str):
    # simulate pulls in numba; import it lazily so that `hsrdyna --help` stays quick
    if name == "simulate":
        from hsrdyna.simulation import simulate

        return simulate
    raise AttributeError(name)
