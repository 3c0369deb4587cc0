"""Layered soil: validation, surface flexibility and Green's function, wave speeds, tables.

The names are imported on first use (PEP 562): checking a config's soil
(:class:`~hsrdyna.soil.layers.Soil`, what every config load does) does not import the wave
speeds' root finders (``scipy.optimize``, about 0.4 s), which a study's solver jobs and the
Snakemake start never call.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: where each public name lives
_EXPORTS: dict[str, tuple[str, ...]] = {
    "hsrdyna.soil.dispersion": ("lowest_wave_speed", "rayleigh_wave_speed"),
    "hsrdyna.soil.flexibility": ("surface_flexibility",),
    "hsrdyna.soil.green": ("surface_green",),
    "hsrdyna.soil.layers": ("Layer", "Soil"),
    "hsrdyna.soil.table": ("GreenTable", "green_table"),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
    "Layer",
    "Soil",
    "surface_flexibility",
    "surface_green",
    "lowest_wave_speed",
    "rayleigh_wave_speed",
    "green_table",
    "GreenTable",
]

if TYPE_CHECKING:  # the names for static tools; at run time: __getattr__
    from hsrdyna.soil.dispersion import lowest_wave_speed, rayleigh_wave_speed  # noqa: F401
    from hsrdyna.soil.flexibility import surface_flexibility  # noqa: F401
    from hsrdyna.soil.green import surface_green  # noqa: F401
    from hsrdyna.soil.layers import Layer, Soil  # noqa: F401
    from hsrdyna.soil.table import GreenTable, green_table  # noqa: F401


def __getattr__(name: str):
    """Import the module of a public name when the name is first used."""
    try:
        module = _MODULE_OF[name]
    except KeyError:
        raise AttributeError(f"module 'hsrdyna.soil' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
