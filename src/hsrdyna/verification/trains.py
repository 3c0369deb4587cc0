"""Verification of trains and observation outputs: the studies, their table and its section.

Each row of the table is one check: what was computed, the measured value, the tolerance the
tests use and whether it holds. ``hsrdyna verify-trains`` runs the studies
(about a minute on one core) and writes ``docs/data/verification_trains.csv`` and
``docs/verification_trains.md``.

The checks:

1. identical cars on a smooth, very stiff track (k = 1e12 N/m², the rail bowl 0.07 m long)
   respond identically: largest per-car difference of the contact forces / P0;
2. two cars 50 m apart superpose: ground force at two points against the sum of two
   single-car histories shifted by the car spacing (a = 0.1 mm, no contact loss); at 25 m the
   same comparison measures the cars' interaction through the rail (information);
3. the ground forces of bays tiling the rail in static equilibrium sum to the train's load;
4. ground force and accelerations converge: peaks with dt/4 and h/2 against the default;
5. the car body's acceleration spectrum, free decay after the rough zone, peaks at the damped
   bounce frequency of the vehicle's eigenproblem (wheels held), within 1.5 frequency bins;
6. a 2-car train in the moving window against one long fixed mesh: DAF over the default
   grid's corners.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.linalg import eig
from scipy.signal import periodogram

from hsrdyna.config.loader import Config, load_config
from hsrdyna.fileio import atomic_write
from hsrdyna.markdown import markdown_table
from hsrdyna.model.build import build_model
from hsrdyna.model.limits import UnresolvedInputWarning
from hsrdyna.outputs.observation import GROUND_BAY, observation_row, split_observation
from hsrdyna.physics.vehicle import half_vehicle
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate

__all__ = [
    "TRAINS_TABLE",
    "train_checks",
    "trains_passed",
    "trains_section",
    "trains_table",
    "write_trains_docs",
]

TRAINS_TABLE = "verification_trains.csv"  #: the table's file name in docs/data


def _model(cfg: Config, over: dict, v: float = 200.0, lam: float = 1.0, a: float = 0.5):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UnresolvedInputWarning)
        return build_model(cfg.replace(over), v, lam, a)


def _identical(cfg: Config) -> float:
    over = {"train.cars": 3, "track.foundation.stiffness": 1e12, "solver.allow_unresolved": True}
    m = _model(cfg, over, a=0.0)
    f = integrate(m).contact_force
    P0 = m.vehicle.static_wheel_load
    return max(float(np.abs(f[:, 4 * c : 4 * c + 4] - f[:, :4]).max()) for c in (1, 2)) / P0


def _superposition(cfg: Config, car_length: float) -> float:
    base = {"output.observation_points": [40.0, 45.0], "train.car_length": car_length}
    m = _model(cfg, {**base, "train.cars": 2}, 250.0, 1.0, 0.1)
    r = integrate(m)
    r1 = integrate(_model(cfg, {**base, "scenario.run_out": 5.0 + car_length}, 250.0, 1.0, 0.1))
    ks = round(car_length / m.speed / (r.time[1] - r.time[0]))
    n = r.time.size
    g = split_observation(r.observation, 2, 2).ground_force
    g1 = split_observation(r1.observation, 2, 1).ground_force
    s = np.zeros_like(g)
    for c in range(2):
        s[c * ks :] += g1[: n - c * ks]
    return float(np.abs(g - s).max() / np.abs(g).max())


def _static_sum(cfg: Config) -> float:
    m = _model(cfg, {"train.cars": 2, "solver.mode": "fixed"}, a=0.0)
    st = static_equilibrium(m)
    nodes = m.mesh.nodes
    pts = np.arange(nodes[0] + GROUND_BAY / 2, nodes[-1] - GROUND_BAY / 2, GROUND_BAY)
    z = np.zeros_like(st.rail)
    row = observation_row(pts, nodes, st.rail, z, z, st.vehicle * 0, 2, m.config.track.foundation)
    load = st.contact_force.sum()
    return float(abs(row[2 * pts.size : 3 * pts.size].sum() - load) / load)


def _peaks(cfg: Config, dt: float, h: float) -> dict[str, np.ndarray]:
    over = {
        "output.observation_points": [30.0, 35.0],
        "train.cars": 2,
        "solver.time_step": dt,
        "track.mesh.fine_element_size": h,
        "output.sample_interval": None,
    }
    o = split_observation(integrate(_model(cfg, over)).observation, 2, 2)
    names = ("ground_force", "rail_acceleration", "car_body_acceleration", "bogie_acceleration")
    return {k: np.abs(getattr(o, k)).max(axis=0) for k in names}


def _bounce(cfg: Config) -> tuple[float, float, float]:
    m = _model(cfg, {"scenario.run_out": 400.0, "output.sample_interval": 1e-3}, 100.0)
    r = integrate(m)
    a = split_observation(r.observation, 0, 1).car_body_acceleration[:, 0]
    t = r.time
    free = t > (m.irregularity.extent[1] + 15.0) / m.speed
    f, p = periodogram(a[free] - a[free].mean(), fs=1 / (t[1] - t[0]), window="hann")
    low = (f > 0.2) & (f < 5.0)
    peak = float(f[low][np.argmax(p[low])])
    hv = half_vehicle(m.config.vehicle)
    idx = np.arange(6)
    M, C, K = (A[np.ix_(idx, idx)] for A in (hv.M, hv.C, hv.K))
    A = np.block([[np.zeros((6, 6)), np.eye(6)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam, vec = eig(A)
    up = lam.imag > 0
    share = np.abs(vec[0, up]) / np.linalg.norm(vec[:6, up], axis=0)
    fb = float(np.abs(lam[up][np.argmax(share)].imag) / (2 * np.pi))
    return peak, fb, float(f[1])


def _window_vs_fixed(cfg: Config) -> float:
    worst = 0.0
    for v in (100.0, 400.0):
        for lam in (0.5, 2.0):
            for a in (0.25, 1.0):
                daf = {}
                for mode in ("window", "fixed"):
                    m = _model(cfg, {"train.cars": 2, "solver.mode": mode}, v, lam, a)
                    daf[mode] = integrate(m).max_contact_force / m.train.static_wheel_load
                worst = max(worst, float(np.abs(daf["window"] / daf["fixed"] - 1).max()))
    return worst


def train_checks(cfg: Config | None = None) -> pd.DataFrame:
    """Run the studies; one row per check: ``check``, ``value``, ``tolerance``, ``passed``
    (None for information rows)."""
    cfg = load_config() if cfg is None else cfg
    rows = [
        (
            "identical cars, smooth stiff track: max per-car force difference / P0",
            _identical(cfg),
            1e-5,
        ),
        (
            "2 cars 50 m apart: ground force vs shifted single-car sum (relative)",
            _superposition(cfg, 50.0),
            1e-3,
        ),
        (
            "2 cars 25 m apart: the same (information: the cars' interaction via the rail)",
            _superposition(cfg, 25.0),
            None,
        ),
        (
            "static ground force over all bays vs the train's load (relative)",
            _static_sum(cfg),
            1e-6,
        ),
    ]
    base, fine = _peaks(cfg, 5e-5, 0.25), _peaks(cfg, 1.25e-5, 0.125)
    tol = {
        "ground_force": 0.01,
        "rail_acceleration": 0.02,
        "car_body_acceleration": 0.02,
        "bogie_acceleration": 0.02,
    }
    for k, t in tol.items():
        rows.append(
            (
                f"peak {k}: default vs dt/4 and h/2 (relative)",
                float(np.abs(base[k] / fine[k] - 1).max()),
                t,
            )
        )
    peak, fb, df = _bounce(cfg)
    what = f"car body spectrum peak {peak:.3f} Hz vs damped bounce {fb:.3f} Hz"
    rows.append((f"{what}: abs. difference [Hz]", abs(peak - fb), 1.5 * df))
    rows.append(
        (
            "2-car window vs long fixed mesh: max DAF difference over the grid corners",
            _window_vs_fixed(cfg),
            0.005,
        )
    )
    return pd.DataFrame(
        [
            {"check": c, "value": v, "tolerance": t, "passed": None if t is None else bool(v <= t)}
            for c, v, t in rows
        ]
    )


def trains_table(table: pd.DataFrame) -> str:
    """The table of :func:`train_checks` in Markdown (no trailing newline)."""
    rows = []
    for r in table.itertuples():
        tol = "—" if pd.isna(r.tolerance) else f"{r.tolerance:.3g}"
        res = "information" if pd.isna(r.tolerance) else ("pass" if r.passed else "**FAIL**")
        rows.append([r.check, f"{r.value:.3g}", tol, res])
    return markdown_table(["check", "measured", "tolerance", "result"], rows)


def trains_passed(table: pd.DataFrame) -> bool:
    """Whether every check of the table that has a tolerance holds."""
    return all(
        bool(p) for p, t in zip(table.passed, table.tolerance, strict=True) if not pd.isna(t)
    )


def trains_section(table: pd.DataFrame) -> str:
    """The page docs/verification_trains.md of the table."""
    lines = [trains_table(table)]
    return (
        "## Trains and observation outputs\n\n"
        "Generated by `hsrdyna verify-trains` (module "
        "`hsrdyna.verification.trains`); do not edit by hand. Built-in default configuration "
        "unless a row says otherwise. The tolerances are those of `tests/test_train.py` and "
        "`tests/test_observation.py`.\n\n" + "\n".join(lines) + "\n"
    )


def write_trains_docs(docs: Path) -> pd.DataFrame:
    """Run the studies and write ``docs/data/verification_trains.csv`` and
    ``docs/verification_trains.md`` under ``docs``; returns the table."""
    table = train_checks()
    csv = docs / "data" / TRAINS_TABLE
    csv.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(csv, lambda tmp: table.to_csv(tmp, index=False))
    md = docs / "verification_trains.md"
    atomic_write(md, lambda tmp: tmp.write_text(trains_section(table), encoding="utf-8"))
    return table
