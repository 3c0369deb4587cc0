"""hsrdyna: dynamic wheel-rail forces of a high-speed train on an irregular track."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("hsrdyna")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

from hsrdyna.config import Config, ConfigError, load_config  # noqa: E402

__all__ = ["Config", "ConfigError", "load_config", "simulate", "__version__"]


def __getattr__(name: str):
    # simulate pulls in numba; import it lazily so that `hsrdyna --help` stays quick
    if name == "simulate":
        from hsrdyna.simulation import simulate

        return simulate
    raise AttributeError(name)
