"""The seed's hybrid against the paper's method: x_a/x_stat and F/F0 of the two centre runs (the seed's
section 6: with the kept modes only in the interaction x_a/x_stat oscillates about a level below 1)."""

from __future__ import annotations

import matplotlib.pyplot as plt

from railtrack.io.netcdf import zone_limits
from railtrack.plotting.style import save


def hybrid_wheel_histories(datasets: dict, path) -> None:
    """x_a/x_stat and F/F0 against the wheel position, one line per labelled run; the zone shaded."""
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for label, ds in datasets.items():
        x = ds.wheel_position.values
        ax[0].plot(x, ds.wheel_displacement_normalised, lw=1, label=label)
        ax[1].plot(x, ds.contact_force_normalised, lw=1, label=label)
    lo, hi = zone_limits(next(iter(datasets.values())))
    for a in ax:
        a.axhline(1.0, color="0.6", lw=0.8, ls="--")
        a.axvspan(lo, hi, color="0.93", zorder=0)
    ax[0].set_ylabel(r"$x_a / x_{stat}$")
    ax[1].set_ylabel(r"$F_a / F_0$")
    ax[1].set_xlabel("wheel position x [m] (evaluated zone shaded)")
    ax[0].legend(fontsize=8)
    save(fig, path)
