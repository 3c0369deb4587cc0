"""Checksums and reference values of a sample of case files, for the results-unchanged test.

Two layers (``tests/test_unchanged.py``):

* **bitwise**: a sha256 digest of every number a case file holds, recorded *per machine*
  (:func:`fingerprint`: CPU model, LLVM host CPU, numpy/scipy/numba/llvmlite versions, BLAS
  library and core type), in ``tests/data/checksums.json``. Another CPU or library build changes
  the last bits (numba/LLVM code generation, OpenBLAS kernels), so a machine is only compared
  with its own recorded set.
* **values**: the reference numbers themselves (contact force, wheel displacement, DAF,
  max/min contact force per sample case; force, wheel displacement and linear DAF per steady
  state) in ``tests/data/reference_values.npz``, compared on every machine within round-off
  bounds (:func:`compare_values`).

Commands (run from the repository root, on **unchanged** code: a commit whose results are
known to be those recorded, e.g. a clean checkout of the last main commit)::

    python3 tests/_checksums.py                  # print this machine's digests (JSON)
    python3 tests/_checksums.py --fingerprint    # print this machine's fingerprint
    python3 tests/_checksums.py --record         # add/replace this machine's digests
    python3 tests/_checksums.py --record-values  # rewrite the reference values (see below)

``--record-values`` is only for a change that is meant to change results (its issue says so);
the reference values were recorded from commit cda9e19. A variable is hashed as float64 values
(bool and int flags too), so that a change of storage type that keeps every value (e.g. a CF
flag variable) does not count as a change of result.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"
CHECKSUMS = DATA / "checksums.json"
VALUES = DATA / "reference_values.npz"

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
#: case variables kept as reference values (the round-off bounds are in compare_values)
CASE_VALUES = (
    "contact_force",
    "wheel_displacement",
    "daf",
    "max_contact_force",
    "min_contact_force",
    "static_wheel_load",
)
#: relative round-off bound: contact forces within RTOL * P0 (static wheel load, N), DAFs within
#: RTOL relative, displacements within RTOL * their largest magnitude in the reference record
RTOL = 1e-9
#: OpenBLAS core types run by ``--record-values`` to measure each case's round-off spread (the
#: reference itself is recorded with the machine's own core type)
CORETYPES = ("Prescott", "Core2", "Nehalem", "Sandybridge", "Haswell", "Zen", "SkylakeX")
#: a bound is at least SAFETY x the largest difference between those core types' results
SAFETY = 10.0
#: the quantities that get a measured bound, per case
SPREAD = ("contact_force", "wheel_displacement", "daf", "max_contact_force", "min_contact_force")


def case_key(v: float, lam: float, a: float, mode: str) -> str:
    return f"{v:g}_{lam:g}_{a:g}_{mode}"


def steady_key(v: float, lam: float, a: float) -> str:
    return f"{v:g}_{lam:g}_{a:g}"


def digest(values) -> str:
    a = np.ascontiguousarray(np.asarray(values, dtype=np.float64))
    return hashlib.sha256(a.tobytes() + str(a.shape).encode()).hexdigest()[:20]


def case_digests(ds) -> dict[str, str]:
    out = {name: digest(ds[name].values) for name in ds.variables}
    for name in ATTRS:
        if name in ds.attrs:
            out[f"attr:{name}"] = digest(ds.attrs[name])
    return out


def case_values(ds) -> dict[str, np.ndarray]:
    """The reference values of one case file (float64 arrays, SI units as in the file)."""
    return {name: np.asarray(ds[name].values, dtype=np.float64) for name in CASE_VALUES}


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    if sys.platform == "darwin":
        try:
            out = subprocess.run(
                ["sysctl", "-n", "machdep.cpu.brand_string"], capture_output=True, text=True
            )
            if out.stdout.strip():
                return out.stdout.strip()
        except OSError:
            pass
    return platform.processor() or platform.machine()


def _blas() -> str:
    """The BLAS numpy links (name and version) and the core type it runs (OpenBLAS)."""
    try:
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        name = f"{blas.get('name', '?')} {blas.get('version', '?')}"
    except Exception:  # numpy < 1.25 or an unusual build
        name = "unknown"
    core = os.environ.get("OPENBLAS_CORETYPE")
    if core is None:
        try:
            import threadpoolctl

            archs = {i.get("architecture") for i in threadpoolctl.threadpool_info()}
            core = ",".join(sorted(str(a) for a in archs if a)) or "auto"
        except ImportError:
            core = "auto"
    return f"{name} core={core}"


def fingerprint() -> dict[str, str]:
    """What decides the last bits of a result on this machine.

    Returns
    -------
    dict
        ``cpu`` (model name), ``llvm_cpu`` (the CPU numba compiles for), the numpy, scipy,
        numba and llvmlite versions and ``blas`` (library, version and core type, e.g.
        ``OPENBLAS_CORETYPE``).
    """
    import llvmlite
    import llvmlite.binding
    import numba
    import scipy

    return {
        "cpu": _cpu_model(),
        "llvm_cpu": llvmlite.binding.get_host_cpu_name(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "llvmlite": llvmlite.__version__,
        "blas": _blas(),
    }


def fingerprint_key(fp: dict[str, str] | None = None) -> str:
    fp = fingerprint() if fp is None else fp
    return "; ".join(f"{k}={fp[k]}" for k in sorted(fp))


def compute(values: bool = False):
    """Simulate the sample once; the digests, and with ``values=True`` the reference values too.

    Returns
    -------
    dict or (dict, dict)
        ``{"cases": {key: digests}, "steady": {key: digests}}``; with ``values=True`` also
        ``{"cases": {key: {name: array}}, "steady": {key: {name: array}}}`` (steady force and
        wheel displacement as complex amplitudes, N and m).
    """
    import hsrdyna

    try:
        from hsrdyna.steady.coupled import linear_steady_state
    except ImportError:  # the layout before the subpackages (the baseline commit cda9e19)
        from hsrdyna.steady import linear_steady_state

    cases, case_vals = {}, {}
    for v, lam, a, mode in SAMPLE:
        cfg = hsrdyna.load_config(overrides={"solver.mode": mode})
        ds = hsrdyna.simulate(cfg, speed_kmh=v, wavelength_m=lam, amplitude_mm=a, progress=False)
        cases[case_key(v, lam, a, mode)] = case_digests(ds)
        case_vals[case_key(v, lam, a, mode)] = case_values(ds)
    steady, steady_vals = {}, {}
    cfg = hsrdyna.load_config()
    for v, lam, a in STEADY:
        st = linear_steady_state(cfg, v, lam, a)
        steady[steady_key(v, lam, a)] = {
            "force": digest(np.stack([st.force.real, st.force.imag])),
            "wheel_displacement": digest(
                np.stack([st.wheel_displacement.real, st.wheel_displacement.imag])
            ),
            "daf_lin": digest(st.daf_lin),
        }
        steady_vals[steady_key(v, lam, a)] = {
            "force": np.asarray(st.force, dtype=np.complex128),
            "wheel_displacement": np.asarray(st.wheel_displacement, dtype=np.complex128),
            "daf_lin": np.asarray(st.daf_lin, dtype=np.float64),
        }
    digests = {"cases": cases, "steady": steady}
    if values:
        return digests, {"cases": case_vals, "steady": steady_vals}
    return digests


# ---------------------------------------------------------------------------- recorded data


def load_checksums() -> dict:
    """``{fingerprint_key: {"fingerprint", "recorded_from", "cases", "steady"}}``."""
    return json.loads(CHECKSUMS.read_text())["machines"]


def checksums_for_this_machine() -> tuple[str, dict | None]:
    key = fingerprint_key()
    return key, load_checksums().get(key)


def save_values(vals: dict, path: Path = VALUES) -> None:
    flat = {}
    for group in ("cases", "steady"):
        for key, named in vals[group].items():
            for name, arr in named.items():
                flat[f"{group}.{key}.{name}"] = arr
    np.savez_compressed(path, **flat)


def load_values(path: Path = VALUES) -> dict:
    out: dict = {"cases": {}, "steady": {}}
    with np.load(path) as z:
        for flat in z.files:
            group, rest = flat.split(".", 1)
            key, name = rest.rsplit(".", 1)
            out[group].setdefault(key, {})[name] = z[flat]
    return out


# ---------------------------------------------------------------------------- comparison


def _excess(new: np.ndarray, old: np.ndarray, bound: float) -> float:
    """Largest |new - old| / bound (inf for a shape change or a NaN)."""
    new, old = np.asarray(new), np.asarray(old)
    if new.shape != old.shape:
        return np.inf
    if new.size == 0:
        return 0.0
    d = np.abs(new - old)
    if not np.all(np.isfinite(d)):
        return np.inf
    return float(d.max() / bound)


def case_bounds(ref: dict[str, np.ndarray]) -> dict[str, float]:
    """Absolute round-off bounds of one sample case's reference values.

    The floor: contact forces (``contact_force``, ``max_contact_force``, ``min_contact_force``,
    ``static_wheel_load``) within ``RTOL * P0``, P0 the static wheel load [N]; ``daf`` within
    ``RTOL * |daf|`` (relative); ``wheel_displacement`` within ``RTOL * max|w|`` [m] (the
    wheel's displacement is the static deflection plus the response to the force, so a relative
    round-off of RTOL in the force is one of RTOL in the displacement's scale).

    A case's time integration converges its contact forces only to the Newton tolerance
    (``solver.newton.tolerance``, 1e-10 x P0), so another last bit in any input gives another
    iterate within it; each loss and re-gain of contact then amplifies the difference. The
    reference therefore stores, per case and quantity, ``bound_<name>`` = SAFETY x the largest
    difference measured between OpenBLAS core types (``--record-values``); the bound is the
    larger of the two.
    """
    p0 = float(np.max(np.abs(ref["static_wheel_load"])))
    force = RTOL * p0
    out = {
        "contact_force": force,
        "max_contact_force": force,
        "min_contact_force": force,
        "static_wheel_load": force,
        "daf": RTOL * float(np.max(np.abs(ref["daf"]))),
        "wheel_displacement": RTOL * float(np.max(np.abs(ref["wheel_displacement"]))),
    }
    for name in SPREAD:
        if f"bound_{name}" in ref:
            out[name] = max(out[name], float(ref[f"bound_{name}"]))
    return out


def steady_bounds(ref: dict[str, np.ndarray], p0: float) -> dict[str, float]:
    """Round-off bounds of one steady state: force amplitude within ``RTOL * P0`` [N], the
    linear DAF within ``RTOL`` relative, the wheel displacement amplitude within
    ``RTOL * max|w|`` [m] (as :func:`case_bounds`)."""
    return {
        "force": RTOL * p0,
        "daf_lin": RTOL * float(np.max(np.abs(ref["daf_lin"]))),
        "wheel_displacement": RTOL * float(np.max(np.abs(ref["wheel_displacement"]))),
    }


def compare_values(
    new: dict[str, np.ndarray], ref: dict[str, np.ndarray], bounds: dict[str, float]
) -> dict[str, float]:
    """The quantities out of their round-off bound: ``{name: max|new - ref| / bound}`` (> 1),
    a missing quantity or a shape change as ``inf``. Empty: the values are unchanged."""
    out = {}
    for name, bound in bounds.items():
        if name not in new:
            out[name] = np.inf
            continue
        e = _excess(new[name], ref[name], bound)
        if e > 1.0:
            out[name] = e
    return out


def max_differences(new: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> dict[str, float]:
    """``{name: max|new - ref|}`` in the quantity's unit, for reporting."""
    return {
        k: float(np.max(np.abs(np.asarray(new[k]) - np.asarray(ref[k])), initial=0.0))
        for k in ref
        if k in new and np.shape(new[k]) == np.shape(ref[k])
    }


def _git_head() -> str:
    """The commit of the imported hsrdyna source (``+dirty`` for uncommitted changes to it)."""
    import hsrdyna

    src = Path(hsrdyna.__file__).parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=src
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--", "."], capture_output=True, text=True, cwd=src
        ).stdout.strip()
    except OSError:
        return "unknown"
    return (head or "unknown") + ("+dirty" if dirty else "")


def _values_in_subprocess(coretype: str) -> dict:
    """The sample's case values computed with ``OPENBLAS_CORETYPE=coretype``."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "values.npz"
        env = {**os.environ, "OPENBLAS_CORETYPE": coretype}
        subprocess.run([sys.executable, __file__, "--values-to", str(out)], env=env, check=True)
        return load_values(out)


def record_values(vals: dict) -> None:
    """Write the reference values, with each case's bounds from the core types' spread."""
    spread: dict[str, dict[str, float]] = {k: {} for k in vals["cases"]}
    for core in CORETYPES:
        other = _values_in_subprocess(core)["cases"]
        for key, ref in vals["cases"].items():
            for name, d in max_differences(other[key], ref).items():
                if name in SPREAD:
                    spread[key][name] = max(spread[key].get(name, 0.0), d)
        print(f"spread measured with OPENBLAS_CORETYPE={core}", file=sys.stderr)
    for key, named in vals["cases"].items():
        for name, d in spread[key].items():
            named[f"bound_{name}"] = np.float64(SAFETY * d)
    save_values(vals)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--fingerprint", action="store_true", help="print this machine's fingerprint")
    g.add_argument("--record", action="store_true", help="add this machine's digests")
    g.add_argument(
        "--record-values", action="store_true", help="rewrite the reference values (npz)"
    )
    g.add_argument("--values-to", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.fingerprint:
        print(fingerprint_key())
        return
    if not (args.record or args.record_values or args.values_to):
        json.dump(compute(), sys.stdout, indent=1, sort_keys=True)
        print()
        return
    digests, vals = compute(values=True)
    if args.values_to:
        save_values(vals, args.values_to)
    elif args.record:
        data = json.loads(CHECKSUMS.read_text())
        fp = fingerprint()
        data["machines"][fingerprint_key(fp)] = {
            "fingerprint": fp,
            "recorded_from": _git_head(),
            **digests,
        }
        CHECKSUMS.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        print(f"recorded the digests of {fingerprint_key(fp)} in {CHECKSUMS}")
    else:
        record_values(vals)
        print(f"recorded the reference values in {VALUES} (from {_git_head()})")


if __name__ == "__main__":
    main()
