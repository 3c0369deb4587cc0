"""The rail-profile figure: the profile along the track and its PSD against the target.

A front end (matplotlib): :func:`profile_figure` draws a sampled rail profile eta(x) [mm] and,
on log-log axes, its Welch estimate ``G(Omega)`` [m^2/(rad/m)] (one-sided, of the spatial
angular frequency ``Omega = 2 pi / lambda`` [rad/m];
:func:`hsrdyna.physics.irregularity.estimate_psd`)
beside the target spectrum of a random profile. :func:`hsrdyna.plot.save.save_figure` writes it.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["profile_figure"]


def profile_figure(
    x: np.ndarray,
    eta: np.ndarray,
    omega: np.ndarray,
    psd: np.ndarray,
    target: tuple[np.ndarray, np.ndarray] | None = None,
    band: tuple[float, float] | None = None,
    title: str = "",
    target_label: str = "target G(Ω)",
) -> Figure:
    """Profile (top) and PSD estimate vs target (bottom, log-log).

    Parameters
    ----------
    x, eta : (n,) arrays
        Track position [m] and profile [m] (drawn in mm).
    omega, psd : arrays
        Welch estimate: Omega [rad/m] and one-sided G [m^2/(rad/m)]; Omega = 0 is not drawn.
    target : (Omega [rad/m], G [m^2/(rad/m)]), optional
        The spectrum the profile was generated from.
    band : (Omega_min, Omega_max) [rad/m], optional
        The generated band, marked by vertical lines.
    title : str
        Figure title.
    target_label : str
        Legend label of the target.
    """
    fig = Figure(figsize=(8, 7), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, height_ratios=(1, 1.4))
    ax1.plot(x, np.asarray(eta) * 1e3, lw=0.6, color="C0")
    ax1.set_xlabel("track position x [m]")
    ax1.set_ylabel("rail profile η [mm] (up +)")
    ax1.grid(alpha=0.3)
    keep = np.asarray(omega) > 0
    ax2.loglog(
        np.asarray(omega)[keep],
        np.asarray(psd)[keep],
        lw=0.8,
        color="C0",
        label="Welch estimate of the profile",
    )
    if target is not None:
        ax2.loglog(target[0], target[1], "k--", lw=1.5, label=target_label)
        g = np.asarray(target[1])
        ax2.set_ylim(g.min() * 1e-3, g.max() * 10)
    if band is not None:
        for om in band:
            ax2.axvline(om, color="0.5", lw=0.8, ls=":")
        ax2.set_xlim(band[0] / 2, band[1] * 4)
        ax2.text(
            band[0], ax2.get_ylim()[0], " generated band", fontsize=8, color="0.4", va="bottom"
        )
    ax2.set_xlabel("spatial angular frequency Ω = 2π/λ [rad/m]")
    ax2.set_ylabel("one-sided PSD G(Ω) [m²/(rad/m)]")
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
