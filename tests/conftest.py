"""Shared fixtures of the hsrdyna test suite."""

from __future__ import annotations

import pytest

import hsrdyna


@pytest.fixture(scope="session")
def cfg() -> hsrdyna.Config:
    """The default configuration (docs/model.md §8, with the study's converged mesh)."""
    return hsrdyna.load_config()


@pytest.fixture(scope="session")
def base_case() -> dict[str, float]:
    """The paper's base case."""
    return {"speed_kmh": 200.0, "wavelength_m": 1.0, "amplitude_mm": 0.5}
