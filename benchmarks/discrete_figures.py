"""Figures of the discrete-track documentation (docs/model.md, docs/verification.md).

    python3 benchmarks/discrete_figures.py receptance   # docs/figures/track_receptance.png
    python3 benchmarks/discrete_figures.py transition   # docs/figures/transition.png
    python3 benchmarks/discrete_figures.py figure5      # docs/figures/figure5_discrete.png
                                                        # + docs/data/figure5_*.csv (kept;
                                                        # --rerun runs the cases again)
    python3 benchmarks/discrete_figures.py convergence  # docs/data/discrete_convergence_*.csv

``figure5`` runs Figure 5's cases (every speed and wavelength of the default grid at
a = 0.5 mm) on continuous track (the defaults) and on discrete track
(config/examples/discrete_track.yaml), one process, and draws them side by side.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
DATA = ROOT / "docs" / "data"


def receptance() -> Path:
    from matplotlib.figure import Figure

    from hsrdyna.config.loader import load_config
    from hsrdyna.physics.receptance import pinned_pinned_frequency, track_receptance
    from hsrdyna.plot.save import save_figure

    cfg = load_config(ROOT / "config" / "examples" / "discrete_track.yaml")
    sp, rail = cfg.track.sleepers, cfg.track.rail
    f = np.geomspace(20.0, 2000.0, 600)
    pos = {"at a sleeper": sp.first, "mid-span": sp.first + sp.spacing / 2}
    r = track_receptance(cfg, f, pos)
    cont = track_receptance(load_config(None), f, {"continuous (defaults)": 0.0})
    fpp = pinned_pinned_frequency(sp.spacing, rail.bending_stiffness, rail.mass_per_length)
    fig = Figure(figsize=(8.0, 4.5), layout="constrained")
    ax = fig.subplots()
    for k, (name, v) in enumerate({**r, **cont}.items()):
        ax.loglog(f, np.abs(v), color=f"C{k}", ls="--" if "continuous" in name else "-", label=name)
    mid = np.abs(r["mid-span"])
    low = f < 300
    f_track = f[low][np.argmax(mid[low])]
    band = (f > 90) & (f < 600)
    f_pad = f[band][np.argmax(np.abs(r["at a sleeper"])[band])]
    ax.axvline(fpp, color="0.4", lw=0.8, ls=":")
    ax.text(fpp, ax.get_ylim()[1], f" pinned-pinned\n {fpp:.0f} Hz", va="top", fontsize=8)
    ax.axvline(f_track, color="0.4", lw=0.8, ls=":")
    ax.text(f_track, ax.get_ylim()[1], f" track\n {f_track:.0f} Hz", va="top", fontsize=8)
    ax.axvline(f_pad, color="0.4", lw=0.8, ls=":")
    label = f" rail and sleepers\n on the ballast\n {f_pad:.0f} Hz"
    ax.text(f_pad, ax.get_ylim()[0], label, va="bottom", fontsize=8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("point receptance |w / F| [m/N]")
    ax.set_title("FE track receptance, discrete defaults (s = 0.6 m, UIC60, Zhai et al. 2004)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="lower left")
    print(
        f"track resonance {f_track:.1f} Hz, rail and sleepers on the ballast {f_pad:.1f} Hz, "
        f"pinned-pinned "
        f"{fpp:.1f} Hz (mid-span peak {f[np.argmax(mid)]:.1f} Hz)"
    )
    return save_figure(fig, [FIGURES / "track_receptance.png"])[0]


def transition() -> Path:
    from matplotlib.figure import Figure

    from hsrdyna.config.loader import load_config
    from hsrdyna.plot.save import save_figure
    from hsrdyna.simulation import simulate

    cfg = load_config(ROOT / "config" / "examples" / "transition.yaml")
    # the same run length on uniform track: one section that changes nothing
    end = cfg.track.sections[-1].end
    uniform = cfg.replace({"track.sections": [{"start": 0.0, "end": end}]})
    fig = Figure(figsize=(9.0, 4.5), layout="constrained")
    ax = fig.subplots()
    for k, v in enumerate((200.0, 300.0)):
        for c, name, ls in ((cfg, "transition", "-"), (uniform, "uniform track", ":")):
            ds = simulate(c, speed_kmh=v, wavelength_m=1.0, amplitude_mm=0.5, progress=False)
            x = ds.wheel_position.sel(wheel=1) if "wheel_position" in ds else None
            if x is None:
                x = v / 3.6 * ds.time + float(ds.wheel_offset.sel(wheel=1))
            p0 = float(ds.static_wheel_load[0])
            ax.plot(
                x,
                ds.contact_force.sel(wheel=1) / 1e3,
                color=f"C{k}",
                ls=ls,
                lw=0.8,
                label=f"{v:g} km/h, {name}",
            )
    for sec in cfg.track.sections:
        ax.axvspan(
            sec.start,
            sec.end,
            color="0.5",
            alpha=0.08 + 0.06 * (sec.sleepers.pad_stiffness / 6.5e7 - 1),
        )
    ax.axhline(p0 / 1e3, color="0.3", lw=0.6)
    ax.set_xlim(20.0, None)
    ax.set_ylim(0.8 * p0 / 1e3, 1.25 * p0 / 1e3)
    ax.set_xlabel("position of the leading wheel x [m]")
    ax.set_ylabel("contact force, leading wheel [kN]")
    ax.set_title(
        "1:4 stiffness transition (30-40 m in three steps; bridge 40-60 m), discrete track"
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return save_figure(fig, [FIGURES / "transition.png"])[0]


def figure5() -> Path:
    import pandas as pd
    from matplotlib.figure import Figure

    from hsrdyna.config.loader import load_config
    from hsrdyna.plot.save import save_figure
    from hsrdyna.simulation import simulate

    cont = load_config(None)
    disc = load_config(ROOT / "config" / "examples" / "discrete_track.yaml")
    tables = {}
    for name, cfg, amp in (
        ("continuous", cont, 0.5),
        ("discrete", disc, 0.5),
        ("discrete_smooth", disc, 0.0),
    ):
        path = DATA / f"figure5_{name}.csv"
        if path.exists() and "--rerun" not in sys.argv:
            tables[name] = pd.read_csv(path)
            continue
        rows = []
        for v in cfg.study.speeds_kmh:
            for lam in cfg.study.wavelengths_m if amp > 0 else (1.0,):
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    ds = simulate(
                        cfg, speed_kmh=v, wavelength_m=lam, amplitude_mm=amp, progress=False
                    )
                for w in (1, 4):
                    rows.append(
                        {
                            "speed_kmh": v,
                            "wavelength_m": lam,
                            "amplitude_mm": amp,
                            "wheel": w,
                            "daf": float(ds.daf.sel(wheel=w)),
                        }
                    )
        df = pd.DataFrame(rows)
        df.to_csv(path, index=False, float_format="%.6g")
        tables[name] = df
        print(name, "done")
    smooth = tables.pop("discrete_smooth")
    fig = Figure(figsize=(11.0, 7.5), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True, sharey=True)
    for row, (name, df) in zip(axes, tables.items(), strict=True):
        for ax, wheel in zip(row, (1, 4), strict=True):
            sub = df[df.wheel == wheel]
            for k, (lam, grp) in enumerate(sub.groupby("wavelength_m")):
                ax.plot(
                    grp.speed_kmh, grp.daf, marker="o", ms=3, color=f"C{k}", label=f"λ = {lam:g} m"
                )
            if name == "discrete":
                sm = smooth[smooth.wheel == wheel]
                ax.plot(
                    sm.speed_kmh, sm.daf, color="0.3", ls="--", lw=1.0, label="smooth rail (a = 0)"
                )
            ax.set_title(f"{name} track, {'front' if wheel == 1 else 'rear'} wheel ({wheel})")
            ax.grid(alpha=0.3)
        row[0].set_ylabel("DAF = max f / P0 [-]")
    for ax in axes[1]:
        ax.set_xlabel("speed V [km/h]")
    axes[0][0].legend(title="a = 0.5 mm")
    axes[1][0].legend(title="a = 0.5 mm", fontsize=8)
    return save_figure(fig, [FIGURES / "figure5_discrete.png"])[0]


def convergence() -> Path:
    """DAF convergence on discrete track: the verification cases at (dt, h) of
    config/examples/discrete_track.yaml against the refinement ladder (dt/4 and h/2 last)."""
    import pandas as pd

    from hsrdyna.config.loader import load_config
    from hsrdyna.verification import tables as vt
    from hsrdyna.verification.discrete import discrete_config
    from hsrdyna.verification.settings import read_settings
    from hsrdyna.verification.studies import convergence_case

    cfg = discrete_config(load_config(None))
    comparison, ladder = [], []
    for case in read_settings(ROOT / "config" / "verification.yaml").cases:
        a, b = convergence_case(cfg, case)
        comparison.append(a)
        ladder.append(b)
    vt.write_table(pd.concat(ladder, ignore_index=True), DATA / "discrete_convergence_ladder.csv")
    return vt.write_table(
        pd.concat(comparison, ignore_index=True), DATA / "discrete_convergence_daf.csv"
    )


if __name__ == "__main__":
    what = [a for a in sys.argv[1:] if not a.startswith("--")] or [
        "receptance",
        "transition",
        "figure5",
    ]
    for name in what:
        print(globals()[name]())
