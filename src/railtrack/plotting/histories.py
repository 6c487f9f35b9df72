"""Figures of one run: stress, wheel and contact-force histories against the wheel position.

Each function reads a run's dataset (:func:`railtrack.io.netcdf.to_dataset` or the NetCDF file).
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from railtrack.io.netcdf import model_of
from railtrack.model.responses import RESPONSES, STRESSES
from railtrack.plotting.style import save


def stress_histories(ds, path):
    """Paper Fig. 2: normalised sigma_A, sigma_B (middle sleeper) and sigma_C (middle bay)."""
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    x = ds.wheel_position.values
    for a, name in zip(ax, STRESSES):
        r = RESPONSES[name]
        dim = r.dimension
        if r.variable not in ds:
            a.text(0.5, 0.5, f"{name}: not available (rigid sleepers)", ha="center", transform=a.transAxes)
            continue
        sec = ds[dim].values[len(ds[dim]) // 2]
        a.plot(x, ds[f"{r.variable}_normalised"].sel({dim: sec}), lw=1)
        a.axhline(1.0, color="0.6", lw=0.8, ls="--")
        a.set_ylabel(f"{r.symbol} / static")
        a.set_title(f"{r.label} at {dim} {sec}", fontsize=9)
    ax[-1].set_xlabel("wheel position x [m]")
    save(fig, path)


def wheel_histories(ds, path):
    """Normalised wheel displacement and contact force against wheel position."""
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    x = ds.wheel_position.values
    ax[0].plot(x, ds.wheel_displacement_normalised, lw=1)
    ax[0].axhline(1.0, color="0.6", lw=0.8, ls="--")
    ax[0].set_ylabel(r"$x_a / x_{stat}$")
    ax[1].plot(x, ds.contact_force_normalised, lw=1)
    ax[1].axhline(1.0, color="0.6", lw=0.8, ls="--")
    ax[1].set_ylabel(r"$F_a / F_0$")
    ax[1].set_xlabel("wheel position x [m]")
    for s in ds.sleeper.values:
        for a in ax:
            a.axvline(s * model_of(ds)["track"]["sleeper_spacing"], color="0.85", lw=0.5, zorder=0)
    save(fig, path)


def contact_force_history(ds, path):
    """Contact force and the irregularity seen by the contact against wheel position; lost contact shaded."""
    F = RESPONSES["contact_force"]
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    x = ds.wheel_position.values
    ax[0].plot(x, F.display(ds[F.variable].values), lw=0.8)
    ax[0].axhline(F.display(model_of(ds)["wheel"]["static_load"]), color="0.6", lw=0.8, ls="--", label="static load")
    lost = ds.in_contact.values == 0
    if lost.any():
        ax[0].fill_between(
            x, 0, 1, where=lost, transform=ax[0].get_xaxis_transform(), color="C3", alpha=0.3, label="contact lost"
        )
    ax[0].set_ylabel(f"{F.label} [{F.display_unit}]")
    ax[0].legend(fontsize=7)
    ax[1].plot(x, ds.irregularity.values * 1e3, lw=0.8, color="C2")
    ax[1].set_ylabel("dip + flat [mm]")
    ax[1].set_xlabel("wheel position x [m]")
    ax[1].invert_yaxis()
    save(fig, path)
