"""Figures of the opt-in targets beyond the paper: speed sweep, alias check, follow-up surface."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from railtrack.plotting.figures import LABELS, _save  # noqa: E402

_SWEEP = [
    ("sigma_rail_seat", 1e-6, "MPa"),
    ("sigma_sleeper_centre", 1e-6, "MPa"),
    ("sigma_rail", 1e-6, "MPa"),
    ("contact_force", 1e-3, "kN"),
]


def speed_sweep(table: pd.DataFrame, resonance: pd.DataFrame, path):
    """Max sigma_A, sigma_B, sigma_C and contact force against speed, one line per point.

    Dashed lines: the critical speeds ``v = f_res S`` (sleeper-passing frequency at the
    coupled wheel-track resonance over a sleeper), dotted ``f_res S / 2`` (its second harmonic).
    """
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    colours = dict(zip(resonance["point"], plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for ax, (name, scale, unit) in zip(axes.flat, _SWEEP):
        if name not in table:
            ax.text(0.5, 0.5, f"{name}: not available", ha="center", transform=ax.transAxes)
            continue
        for point, g in table.groupby("point", sort=False):
            ax.plot(g.speed_kmh, g[name] * scale, "o-", ms=3, color=colours.get(point), label=point)
        for _, r in resonance.iterrows():
            c = colours.get(r["point"])
            ax.axvline(r["critical_speed_sleeper_kmh"], color=c, ls="--", lw=0.8)
            ax.axvline(r["critical_speed_sleeper_kmh"] / 2, color=c, ls=":", lw=0.8)
        ax.set_ylabel(f"max {name.replace('_', ' ')} [{unit}]")
        ax.set_title(LABELS.get(name, name), fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("speed [km/h]")
    lines = ", ".join(
        f"{r['point']}: f_res = {r['f_res_sleeper_hz']:.1f} Hz, v = f_res S = "
        f"{r['critical_speed_sleeper_kmh']:.0f} km/h"
        for _, r in resonance.iterrows()
    )
    fig.suptitle(f"Speed sweep (dashed: v/S = f_res, dotted: 2v/S = f_res)\n{lines}", fontsize=9)
    axes.flat[0].legend(fontsize=8)
    _save(fig, path)


def alias_check(comparison: pd.DataFrame, members: pd.DataFrame, path, responses=None):
    """Per response: main effects (fraction against full) and every 2fi class split into its members."""
    responses = list(responses or comparison.response.unique())
    fig, axes = plt.subplots(
        len(responses), 2, figsize=(15, 3.2 * len(responses)), gridspec_kw={"width_ratios": [1, 3]}, squeeze=False
    )
    for row, r in zip(axes, responses):
        c = comparison[comparison.response == r]
        scale = np.abs(c.loc[c.kind != "mean", "estimate"]).max() or 1.0
        mains = c[c.kind == "main"]
        x = np.arange(len(mains))
        row[0].bar(x - 0.2, mains.main_sum / scale, 0.4, label="full 2^k main effect")
        row[0].bar(x + 0.2, mains.higher_order_sum / scale, 0.4, label="its 3fi+ aliases", color="0.6")
        row[0].plot(x, mains.estimate / scale, "k_", ms=14, mew=2, label="fraction estimate")
        row[0].set_xticks(x, mains.term)
        row[0].set_ylabel(f"{r}\n/ max |estimate|", fontsize=8)
        row[0].axhline(0, color="k", lw=0.5)
        chains = c[c.kind == "2fi chain"]
        m = members[(members.response == r) & (members.term.isin(chains.term))]
        ax = row[1]
        for i, (term, g) in enumerate(zip(chains.term, [m[m.term == t] for t in chains.term])):
            two = g[g.order == 2]
            n = len(two) + 1
            w = 0.8 / n
            for j, (_, mm) in enumerate(two.iterrows()):
                ax.bar(i - 0.4 + (j + 0.5) * w, mm.contribution / scale, w, color=f"C{j}")
                if len(two) > 1:
                    ax.text(
                        i - 0.4 + (j + 0.5) * w,
                        0,
                        mm.member.lstrip("-"),
                        rotation=90,
                        fontsize=6,
                        ha="center",
                        va="bottom" if mm.contribution < 0 else "top",
                    )
            ho = g[g.order >= 3].contribution.sum()
            ax.bar(i - 0.4 + (n - 0.5) * w, ho / scale, w, color="0.6")
            est = chains.loc[chains.term == term, "estimate"].iloc[0]
            ax.plot(i, est / scale, "k_", ms=12, mew=2)
        ax.set_xticks(np.arange(len(chains)), chains.term, rotation=60, fontsize=7)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_title(
            "2fi classes: member 2fis from the full factorial (coloured), their 3fi+ aliases "
            "(grey), fraction estimate (black)",
            fontsize=8,
        )
    axes[0][0].legend(fontsize=7)
    _save(fig, path)


def followup(table: pd.DataFrame, pvs: pd.DataFrame, functions: dict, optimum: pd.DataFrame, path):
    """Top: predicted vs simulated; bottom: slices of each surface through the follow-up centre."""
    names = list(functions)
    factors = next(iter(functions.values()))["factors"]
    fig, axes = plt.subplots(2, len(names), figsize=(3.6 * len(names), 7), squeeze=False)
    from railtrack.doe import EmpiricalFunction

    for j, r in enumerate(names):
        g = pvs[pvs.response == r]
        ax = axes[0][j]
        for kind, gk in g.groupby("kind"):
            ax.plot(gk.simulated, gk.predicted, "o", ms=4, label=kind)
        lo, hi = g[["simulated", "predicted"]].min().min(), g[["simulated", "predicted"]].max().max()
        ax.plot([lo, hi], [lo, hi], color="0.5", lw=0.8)
        fit = functions[r]["fit"]
        ax.set_title(f"{r}\nR2 = {fit['r2']:.4f}, rmse = {fit['rmse']:.3g}", fontsize=8)
        ax.set_xlabel("simulated", fontsize=8)
        ax.set_ylabel("quadratic model", fontsize=8)
        fn = EmpiricalFunction.from_dict(functions[r]["function"])
        x = np.linspace(-1, 1, 101)
        ax = axes[1][j]
        for i, f in enumerate(factors):
            pt = pd.DataFrame({g2: np.zeros_like(x) for g2 in factors})
            pt[f] = x
            ax.plot(x, fn(pt), color=f"C{i}", label=f)
            on_axis = table[(table[[o for o in factors if o != f]] == 0).all(axis=1)]
            sim = g.set_index("run").loc[on_axis.index, "simulated"]
            ax.plot(on_axis[f], sim, "o", color=f"C{i}", ms=4)
        ax.set_xlabel("coded level (others of the follow-up at 0)", fontsize=8)
        ax.set_title("slices of the surface; dots: simulated", fontsize=8)
    axes[0][0].legend(fontsize=7)
    axes[1][0].legend(fontsize=7)
    _save(fig, path)
