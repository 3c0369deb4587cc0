"""The Timoshenko rail of the solver against the independent time-domain reference.

``hsrdyna.verification.timoshenko_reference``: linear Timoshenko elements with one-point shear
integration on a long fixed graded mesh, its own average-acceleration Newmark and Hertz
contact. Prints, per case, the solver's peak contact force per static load (0.1 m IIE mesh,
window mode, the case's time step; also for the Euler-Bernoulli rail and for 1.5 x and 0.5 x
the shear modulus) and the reference's under each (h [m], dt factor). Run from the repository
root, e.g.::

    PYTHONPATH=src python3 docs/examples/timoshenko_reference.py continuous \\
        flat:100 flat:200 0.2:200 0.2:300 --steps 0.01:1 0.005:1 0.01:0.5

Cases (``kind:speed_kmh``): ``flat`` is a 50 mm flat on wheel 4 (dt = 2e-5 s), first impact
only (the run ends when wheel 4 is 0.6 m past the flat's first contact at x = -9 m); a number
is the wavelength [m] of a 0.1 mm sinusoid over x = 13-15 m (dt = 1e-5 s), leading wheel,
run until it is 0.2 m past the zone. Each reference run at h = 0.005 m takes about a minute.
"""

from __future__ import annotations

import argparse
import time

import hsrdyna
from hsrdyna.model.build import build_model
from hsrdyna.solver.newmark import integrate
from hsrdyna.verification.timoshenko_reference import timoshenko_reference_run


def model(support: str, kind: str, speed: float, extra: dict | None = None):
    over = {
        "track.support": support,
        "track.rail.beam": "timoshenko",
        "track.mesh.fine_element_size": 0.1,
        "output.sample_interval": None,
    }
    if kind == "flat":
        over.update(
            {
                "irregularity.kind": "none",
                "solver.time_step": 2e-5,
                "irregularity.wheel_flats": [{"wheel": 4, "length": 0.05, "first_contact": -9.0}],
            }
        )
        wl = amp = None
    else:
        over.update(
            {
                "irregularity.rough_start": 13.0,
                "irregularity.rough_length": 2.0,
                "solver.time_step": 1e-5,
            }
        )
        wl, amp = float(kind), 0.1
    if support == "discrete":
        over["solver.reinjection_interval"] = 1.2
    over.update(extra or {})
    return build_model(hsrdyna.load_config(overrides=over), speed, wl, amp)


def window(kind: str, m) -> tuple[float, int]:
    """End of the compared run [s] and the wheel (0 leads)."""
    if kind == "flat":
        return (-9.0 + 0.6 + 10.85) / m.speed, 3
    return (15.0 + 0.2 - 10.85) / m.speed, 0


def solver_peak(support: str, kind: str, speed: float, extra: dict | None = None) -> float:
    m = model(support, kind, speed, extra)
    t_end, w = window(kind, m)
    r = integrate(m)
    return float(r.contact_force[r.time <= t_end + 1e-12, w].max()) / m.vehicle.static_wheel_load


def reference_peak(support: str, kind: str, speed: float, h: float, dt_factor: float) -> float:
    m = model(support, kind, speed)
    t_end, w = window(kind, m)
    rr = timoshenko_reference_run(m, h, m.time_step * dt_factor, t_end)
    return float(rr.contact_force[:, w].max()) / rr.static_wheel_load


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("support", choices=["continuous", "discrete"])
    ap.add_argument("cases", nargs="+", help="kind:speed_kmh, e.g. flat:100 0.2:200")
    ap.add_argument("--steps", nargs="+", default=["0.01:1", "0.005:1", "0.01:0.5"])
    a = ap.parse_args()
    steps = [tuple(float(v) for v in s.split(":")) for s in a.steps]
    for c in a.cases:
        kind, speed = c.split(":")[0], float(c.split(":")[1])
        got = solver_peak(a.support, kind, speed)
        eb = solver_peak(a.support, kind, speed, {"track.rail.beam": "euler_bernoulli"})
        g15 = solver_peak(a.support, kind, speed, {"track.rail.shear_modulus": 1.215e11})
        g05 = solver_peak(a.support, kind, speed, {"track.rail.shear_modulus": 4.05e10})
        print(f"{a.support} {c}: solver {got:.4f}, EB {eb:.4f}, 1.5 G {g15:.4f}, 0.5 G {g05:.4f}")
        for h, f in steps:
            t0 = time.time()
            want = reference_peak(a.support, kind, speed, h, f)
            print(
                f"  reference h {h} m, dt x {f}: {want:.4f}; solver / reference - 1 "
                f"{got / want - 1:+.3%} (EB {eb / want - 1:+.2%}, 1.5 G {g15 / want - 1:+.2%}, "
                f"0.5 G {g05 / want - 1:+.2%}) [{time.time() - t0:.0f} s]",
                flush=True,
            )


if __name__ == "__main__":
    main()
