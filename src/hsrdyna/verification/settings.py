"""What the verification studies run: the cases, the time-domain grid and its refinements.

The defaults are the cases of the published report (the paper's base case and the corners of
the default study grid). :func:`read_settings` reads a YAML file of the same keys, so that a
test can run the whole verification workflow on one or two cheap cases.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from hsrdyna.config.yamlio import read_yaml
from hsrdyna.errors import ConfigError
from hsrdyna.study.cases import Case

__all__ = [
    "BASE_CASE",
    "CORNER_CASES",
    "VerificationCase",
    "VerificationSettings",
    "read_settings",
    "settings_from_dict",
]


#: One (V, lambda, a) case of the convergence and window studies: the study's case triple
#: (:class:`hsrdyna.study.cases.Case`, sinusoidal, no extra axes); ``file_label`` names its
#: files, ``kwargs`` are the arguments of :func:`hsrdyna.simulate`.
VerificationCase = Case


#: the paper's base case
BASE_CASE = VerificationCase(200.0, 1.0, 0.5)
#: the corners of the default study grid
CORNER_CASES = tuple(
    VerificationCase(v, lam, a) for v in (100.0, 400.0) for lam in (0.5, 2.0) for a in (0.25, 1.0)
)


@dataclass(frozen=True)
class VerificationSettings:
    """The runs behind the verification report.

    Attributes
    ----------
    cases : tuple of VerificationCase
        Cases of the DAF convergence study and of the window studies.
    td_fd_speeds_kmh : tuple of float
        Speeds [km/h] of the time-domain vs frequency-domain check.
    td_fd_wavelengths_m : tuple of float
        Wavelengths [m] of that check.
    td_fd_amplitude_mm : float
        Irregularity amplitude [mm] of that check (small: the linearisation must hold).
    td_fd_overrides : dict
        Dotted-key overrides of its time-domain runs (a long rough zone, so that the response
        reaches its periodic steady state); everything else is the configuration's own.
    td_fd_sensitivity : tuple of (float, float)
        (fine element size [m], time step as a fraction of the configured one) of the
        discretisation-sensitivity runs; the configured mesh and time step are always run.
    fd_curve_speed_step_kmh : float
        Speed step [km/h] of the frequency-domain curve drawn beside the time-domain points.
    """

    cases: tuple[VerificationCase, ...] = (BASE_CASE, *CORNER_CASES)
    td_fd_speeds_kmh: tuple[float, ...] = (100.0, 200.0, 300.0, 400.0)
    td_fd_wavelengths_m: tuple[float, ...] = (0.5, 1.0, 2.0)
    td_fd_amplitude_mm: float = 0.01
    td_fd_overrides: Mapping[str, Any] = field(
        default_factory=lambda: {"irregularity.rough_length": 150.0}
    )
    td_fd_sensitivity: tuple[tuple[float, float], ...] = (
        (0.5, 1.0),
        (0.25, 1.0),
        (0.125, 1.0),
        (0.125, 0.5),
    )
    fd_curve_speed_step_kmh: float = 2.0

    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists, dicts) that :func:`settings_from_dict` reads back."""
        return {
            "cases": [[c.speed_kmh, c.wavelength_m, c.amplitude_mm] for c in self.cases],
            "td_fd_speeds_kmh": list(self.td_fd_speeds_kmh),
            "td_fd_wavelengths_m": list(self.td_fd_wavelengths_m),
            "td_fd_amplitude_mm": self.td_fd_amplitude_mm,
            "td_fd_overrides": dict(self.td_fd_overrides),
            "td_fd_sensitivity": [list(p) for p in self.td_fd_sensitivity],
            "fd_curve_speed_step_kmh": self.fd_curve_speed_step_kmh,
        }

    def case(self, label: str) -> VerificationCase:
        """The case of a file-name label (:attr:`VerificationCase.file_label`)."""
        for c in self.cases:
            if c.file_label == label:
                return c
        raise ConfigError(
            f"verification case {label!r}: not one of {[c.file_label for c in self.cases]}"
        )


def _floats(key: str, value: Any) -> tuple[float, ...]:
    if not isinstance(value, list | tuple) or not value:
        raise ConfigError(f"{key} = {value!r}: a non-empty list of numbers is required")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
            raise ConfigError(f"{key} = {value!r}: every entry must be a positive number")
        out.append(float(v))
    return tuple(out)


def settings_from_dict(data: Mapping[str, Any] | None) -> VerificationSettings:
    """Settings from plain data (keys as :class:`VerificationSettings`; missing keys default).

    Raises
    ------
    hsrdyna.ConfigError
        Naming the dotted key (``verification.<key>``), its value and what is allowed.
    """
    data = dict(data or {})
    known = {f.name for f in fields(VerificationSettings)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(
            f"verification.{unknown[0]}: unknown key; allowed: {', '.join(sorted(known))}"
        )
    kw: dict[str, Any] = {}
    if "cases" in data:
        cases = data["cases"]
        if not isinstance(cases, list) or not cases:
            raise ConfigError(f"verification.cases = {cases!r}: a non-empty list is required")
        out = []
        for i, c in enumerate(cases):
            v = _floats(f"verification.cases[{i}]", c)
            if len(v) != 3:
                raise ConfigError(
                    f"verification.cases[{i}] = {c!r}: [speed_kmh, wavelength_m, amplitude_mm]"
                )
            out.append(VerificationCase(*v))
        kw["cases"] = tuple(out)
    for key in ("td_fd_speeds_kmh", "td_fd_wavelengths_m"):
        if key in data:
            kw[key] = _floats(f"verification.{key}", data[key])
    for key in ("td_fd_amplitude_mm", "fd_curve_speed_step_kmh"):
        if key in data:
            kw[key] = _floats(f"verification.{key}", [data[key]])[0]
    if "td_fd_overrides" in data:
        over = data["td_fd_overrides"]
        if not isinstance(over, Mapping):
            raise ConfigError(
                f"verification.td_fd_overrides = {over!r}: a mapping of dotted keys is required"
            )
        kw["td_fd_overrides"] = dict(over)
    if "td_fd_sensitivity" in data:
        sens = data["td_fd_sensitivity"]
        if not isinstance(sens, list):
            raise ConfigError(
                f"verification.td_fd_sensitivity = {sens!r}: a list of "
                "[fine_element_size, time_step_factor] is required"
            )
        pairs = []
        for i, s in enumerate(sens):
            p = _floats(f"verification.td_fd_sensitivity[{i}]", s)
            if len(p) != 2:
                raise ConfigError(
                    f"verification.td_fd_sensitivity[{i}] = {s!r}: "
                    "[fine_element_size, time_step_factor]"
                )
            pairs.append((p[0], p[1]))
        kw["td_fd_sensitivity"] = tuple(pairs)
    return VerificationSettings(**kw)


def read_settings(path: str | Path | None) -> VerificationSettings:
    """Settings from a YAML file (its top-level keys as :class:`VerificationSettings`).

    ``None`` gives the defaults.

    Raises
    ------
    hsrdyna.ConfigError
        If the file does not exist or a value is not allowed.
    """
    if path is None:
        return VerificationSettings()
    if not Path(path).is_file():
        raise ConfigError(f"verification settings {path}: no such file")
    return settings_from_dict(read_yaml(Path(path).read_text(encoding="utf-8")))
