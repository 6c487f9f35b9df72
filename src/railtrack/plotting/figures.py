"""Figures of a run and of the design study (matplotlib, PNG)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from railtrack.io.netcdf import model_of  # noqa: E402

LABELS = {
    "sigma_rail_seat": r"$\sigma_A$ sleeper, rail seat, bottom",
    "sigma_sleeper_centre": r"$\sigma_B$ sleeper centre, top",
    "sigma_rail": r"$\sigma_C$ rail foot, midspan",
    "contact_force": "contact force",
    "wheel_displacement": "wheel displacement",
}


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def stress_histories(ds, path):
    """Paper Fig. 2: normalised sigma_A, sigma_B (middle sleeper) and sigma_C (middle bay)."""
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    x = ds.wheel_position.values
    for a, (name, dim) in zip(
        ax, (("sigma_rail_seat", "sleeper"), ("sigma_sleeper_centre", "sleeper"), ("sigma_rail", "bay"))
    ):
        if name not in ds:
            a.text(0.5, 0.5, f"{name}: not available (rigid sleepers)", ha="center", transform=a.transAxes)
            continue
        sec = ds[dim].values[len(ds[dim]) // 2]
        a.plot(x, ds[f"{name}_normalised"].sel({dim: sec}), lw=1)
        a.axhline(1.0, color="0.6", lw=0.8, ls="--")
        a.set_ylabel(
            {"sigma_rail_seat": r"$\sigma_A$", "sigma_sleeper_centre": r"$\sigma_B$", "sigma_rail": r"$\sigma_C$"}[name]
            + " / static"
        )
        a.set_title(f"{LABELS[name]} at {dim} {sec}", fontsize=9)
    ax[-1].set_xlabel("wheel position x [m]")
    _save(fig, path)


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
    _save(fig, path)


def main_effects(coded, responses, names, path, factor_names=None):
    """Mean response at the low and high level of every factor (factorial runs)."""
    letters = list(coded.columns)
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, r in zip(axes[0], names):
        y = responses.loc[coded.index, r] / 1e6 if r.startswith("sigma") else responses.loc[coded.index, r]
        for i, f in enumerate(letters):
            lo, hi = y[coded[f] == -1].mean(), y[coded[f] == 1].mean()
            ax.plot([i - 0.3, i + 0.3], [lo, hi], "-o", ms=3)
        ax.set_xticks(range(len(letters)))
        ax.set_xticklabels([factor_names.get(f, f) if factor_names else f for f in letters], rotation=60, fontsize=7)
        ax.set_title(LABELS.get(r, r), fontsize=8)
        ax.set_ylabel("MPa" if r.startswith("sigma") else "")
    _save(fig, path)


def half_normal(effects, names, path):
    """Half-normal plots of |effects| with Lenth's ME and SME."""
    fig, axes = plt.subplots(1, len(names), figsize=(3.4 * len(names), 3.4), squeeze=False)
    for ax, r in zip(axes[0], names):
        e = effects[(effects.response == r) & (effects.kind != "mean")].sort_values("abs_effect")
        m = len(e)
        q = stats.norm.ppf(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m)
        ax.plot(e.abs_effect.values, q, "o", ms=3)
        for _, row in e.tail(4).iterrows():
            ax.annotate(row.term, (row.abs_effect, q[list(e.index).index(row.name)]), fontsize=6)
        me, sme = e.lenth_me.iloc[0], e.lenth_sme.iloc[0]
        ax.axvline(me, color="C1", ls="--", lw=0.8, label="ME")
        ax.axvline(sme, color="C3", ls=":", lw=0.8, label="SME")
        ax.set_title(LABELS.get(r, r), fontsize=8)
        ax.set_xlabel("|effect| [Pa]")
        ax.legend(fontsize=6)
    axes[0][0].set_ylabel("half-normal quantile")
    _save(fig, path)


def interaction(coded, responses, response, chain, path):
    """Interaction plot of the first 2fi of a chain (e.g. 'CD=FG' -> C x D)."""
    a, b = chain.split("=")[0]
    y = responses.loc[coded.index, response]
    fig, ax = plt.subplots(figsize=(4.5, 3.5))
    for lb in (-1, 1):
        means = [y[(coded[a] == la) & (coded[b] == lb)].mean() for la in (-1, 1)]
        ax.plot([-1, 1], means, "-o", label=f"{b} = {lb:+d}")
    ax.set_xticks([-1, 1])
    ax.set_xlabel(f"{a} (coded)")
    ax.set_ylabel(LABELS.get(response, response))
    ax.set_title(f"chain {chain}", fontsize=9)
    ax.legend(fontsize=7)
    _save(fig, path)


def predicted_vs_simulated(pvs, path):
    """Empirical function vs simulation at every design point."""
    names = list(dict.fromkeys(pvs.response))
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, r in zip(axes[0], names):
        d = pvs[pvs.response == r]
        ax.plot(d.simulated, d.predicted, "o", ms=3)
        lim = [min(d.simulated.min(), d.predicted.min()), max(d.simulated.max(), d.predicted.max())]
        ax.plot(lim, lim, color="0.5", lw=0.8)
        ax.set_title(LABELS.get(r, r), fontsize=8)
        ax.set_xlabel("simulated")
    axes[0][0].set_ylabel("predicted")
    _save(fig, path)


def contact_force_history(ds, path):
    """Contact force and the irregularity seen by the contact against wheel position; lost contact shaded."""
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    x = ds.wheel_position.values
    ax[0].plot(x, ds.contact_force.values / 1e3, lw=0.8)
    ax[0].axhline(model_of(ds)["wheel"]["static_load"] / 1e3, color="0.6", lw=0.8, ls="--", label="static load")
    lost = ds.in_contact.values == 0
    if lost.any():
        ax[0].fill_between(
            x, 0, 1, where=lost, transform=ax[0].get_xaxis_transform(), color="C3", alpha=0.3, label="contact lost"
        )
    ax[0].set_ylabel("contact force [kN]")
    ax[0].legend(fontsize=7)
    ax[1].plot(x, ds.irregularity.values * 1e3, lw=0.8, color="C2")
    ax[1].set_ylabel("dip + flat [mm]")
    ax[1].set_xlabel("wheel position x [m]")
    ax[1].invert_yaxis()
    _save(fig, path)
