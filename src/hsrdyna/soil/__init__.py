"""Layered soil: validation, surface flexibility and Green's function, wave speeds, tables."""

from __future__ import annotations

from hsrdyna.soil.dispersion import lowest_wave_speed, rayleigh_wave_speed
from hsrdyna.soil.flexibility import surface_flexibility
from hsrdyna.soil.green import surface_green
from hsrdyna.soil.layers import Layer, Soil
from hsrdyna.soil.table import GreenTable, green_table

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
