"""Moving-window verification, on the command line.

The same studies as the workflow's ``verification_window_vs_fixed`` and
``verification_window_parameters`` rules (one implementation:
:mod:`hsrdyna.verification.studies`), for the cases of ``config/verification.yaml``:

* window vs a long fixed mesh at the same dt: DAF of every wheel (tolerance 0.5 %) and the RMS
  difference of the contact-force histories relative to P0 (tolerance 1 %) ->
  ``docs/data/window_vs_fixed.csv``;
* window length, re-injection interval and fine-zone margin varied: DAF change (tolerance
  0.2 %) -> ``docs/data/window_parameters.csv``.

    python benchmarks/window_study.py
"""

from __future__ import annotations

import pandas as pd
from _common import DATA, ROOT, machine

import hsrdyna
from hsrdyna.verification import settings, studies, tables


def _case(case: settings.VerificationCase) -> str:
    return f"V={case.speed_kmh:5.0f} lambda={case.wavelength_m:3.1f} a={case.amplitude_mm:4.2f}"


def main() -> None:
    cfg = hsrdyna.load_config()
    cases = settings.read_settings(ROOT / "config" / "verification.yaml").cases
    print(machine())
    rows = []
    for case in cases:
        df = studies.window_vs_fixed_case(cfg, case)
        rows.append(df)
        worst, worst_rms = df.rel_diff.max(), df.rms_force_diff_rel_P0.max()
        ok = (df.rel_diff <= df.tolerance).all() and (
            df.rms_force_diff_rel_P0 <= df.rms_tolerance
        ).all()
        print(
            f"window vs fixed {_case(case)}: max DAF diff {100 * worst:.3f} %, "
            f"max RMS force diff {100 * worst_rms:.3f} % P0 {'PASS' if ok else 'FAIL'}",
            flush=True,
        )
    tables.write_table(pd.concat(rows, ignore_index=True), DATA / tables.WINDOW_VS_FIXED)
    prow = []
    for case in cases:
        df = studies.window_parameters_case(cfg, case)
        prow.append(df)
        print(
            f"parameters {_case(case)}: "
            + ", ".join(f"{r.variant} {100 * r.max_daf_rel_diff:.3f} %" for r in df.itertuples()),
            flush=True,
        )
    tables.write_table(pd.concat(prow, ignore_index=True), DATA / tables.WINDOW_PARAMETERS)
    print(f"wrote {DATA / tables.WINDOW_VS_FIXED} and {tables.WINDOW_PARAMETERS}")


if __name__ == "__main__":
    main()
