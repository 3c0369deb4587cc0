"""Layered soil: validation, surface flexibility and Green's function, wave speeds, tables."""

from __future__ import annotations

from hsrdyna.soil.flexibility import surface_flexibility
from hsrdyna.soil.green import surface_green
from hsrdyna.soil.layers import Layer, Soil

__all__ = ["Layer", "Soil", "surface_flexibility", "surface_green"]
