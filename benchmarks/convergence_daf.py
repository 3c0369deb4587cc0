"""DAF convergence in time step and element size, on the command line.

The same study as the workflow's ``verification_convergence`` rule (one implementation:
:func:`hsrdyna.verification.studies.convergence_case`), for the cases of
``config/verification.yaml``, run one after the other. Writes
``docs/data/convergence_daf.csv`` (default vs dt/4 and h/2, tolerance 1 %) and
``docs/data/convergence_ladder.csv`` (every rung of the refinement ladder). The report is
rendered by ``snakemake --cores 2 verification`` (or ``hsrdyna verify``).

    python benchmarks/convergence_daf.py
"""

from __future__ import annotations

import pandas as pd
from _common import DATA, ROOT, machine

import hsrdyna
from hsrdyna.verification import settings, studies, tables


def main() -> None:
    cfg = hsrdyna.load_config()
    cases = settings.read_settings(ROOT / "config" / "verification.yaml").cases
    print(machine())
    print(
        f"default dt = {cfg.solver.time_step:g} s, fine element = "
        f"{cfg.track.mesh.fine_element_size:g} m; refined = dt/4, h/2"
    )
    rows, ladder = [], []
    for case in cases:
        comparison, rungs = studies.convergence_case(cfg, case)
        rows.append(comparison)
        ladder.append(rungs)
        r = comparison.to_dict("records")
        worst = max(x["rel_diff"] for x in r)
        print(
            f"V={case.speed_kmh:5.0f} km/h lambda={case.wavelength_m:3.1f} m "
            f"a={case.amplitude_mm:4.2f} mm  "
            f"DAF1 {r[0]['daf_default']:.4f}/{r[0]['daf_refined']:.4f}  "
            f"DAF4 {r[1]['daf_default']:.4f}/{r[1]['daf_refined']:.4f}  "
            f"max rel diff {100 * worst:.2f} %  "
            f"{'PASS' if worst <= studies.CONVERGENCE_TOLERANCE else 'FAIL'}",
            flush=True,
        )
    tables.write_table(pd.concat(rows, ignore_index=True), DATA / tables.CONVERGENCE_DAF)
    tables.write_table(pd.concat(ladder, ignore_index=True), DATA / tables.CONVERGENCE_LADDER)
    print(f"wrote {DATA / tables.CONVERGENCE_DAF} and {tables.CONVERGENCE_LADDER}")


if __name__ == "__main__":
    main()
