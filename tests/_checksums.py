"""Checksums of every number a case file holds, for the results-unchanged test.

``python tests/_checksums.py > tests/data/checksums.json`` records them (it was run on the
commit before the architecture change, f0afdd6); ``tests/test_unchanged.py`` recomputes them.
A variable is hashed as float64 values (bool and int flags too), so that a change of storage
type that keeps every value (e.g. a CF flag variable) does not count as a change of result.
"""

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np

#: the sample: base case, the 8 corners of the default grid (window mode) and the base case in
#: fixed mode; (speed_kmh, wavelength_m, amplitude_mm, mode)
SAMPLE = [(200.0, 1.0, 0.5, "window"), (200.0, 1.0, 0.5, "fixed")] + [
    (v, lam, a, "window") for v in (100.0, 400.0) for lam in (0.5, 2.0) for a in (0.25, 1.0)
]
#: the steady-state sample (speed_kmh, wavelength_m, amplitude_mm)
STEADY = [(200.0, 1.0, 0.5), (100.0, 0.5, 0.25), (400.0, 2.0, 1.0), (330.0, 1.5, 0.75)]
#: numeric per-case attributes that are results, not metadata
ATTRS = (
    "n_steps",
    "sample_stride",
    "rail_dofs",
    "newton_iterations",
    "reinjections",
    "rough_zone_start_m",
    "rough_zone_end_m",
    "speed_m_per_s",
)


def digest(values) -> str:
    a = np.ascontiguousarray(np.asarray(values, dtype=np.float64))
    return hashlib.sha256(a.tobytes() + str(a.shape).encode()).hexdigest()[:20]


def case_digests(ds) -> dict[str, str]:
    out = {name: digest(ds[name].values) for name in ds.variables}
    for name in ATTRS:
        if name in ds.attrs:
            out[f"attr:{name}"] = digest(ds.attrs[name])
    return out


def compute() -> dict:
    import hsrdyna
    from hsrdyna.steady.coupled import linear_steady_state

    cases = {}
    for v, lam, a, mode in SAMPLE:
        cfg = hsrdyna.load_config(overrides={"solver.mode": mode})
        ds = hsrdyna.simulate(cfg, speed_kmh=v, wavelength_m=lam, amplitude_mm=a, progress=False)
        cases[f"{v:g}_{lam:g}_{a:g}_{mode}"] = case_digests(ds)
    steady = {}
    cfg = hsrdyna.load_config()
    for v, lam, a in STEADY:
        st = linear_steady_state(cfg, v, lam, a)
        steady[f"{v:g}_{lam:g}_{a:g}"] = {
            "force": digest(np.stack([st.force.real, st.force.imag])),
            "wheel_displacement": digest(
                np.stack([st.wheel_displacement.real, st.wheel_displacement.imag])
            ),
            "daf_lin": digest(st.daf_lin),
        }
    return {"cases": cases, "steady": steady}


if __name__ == "__main__":
    json.dump(compute(), sys.stdout, indent=1, sort_keys=True)
    print()
