"""Figures of the design study: main effects, half-normal plot, interaction, empirical function."""

from __future__ import annotations

import matplotlib.pyplot as plt

from railtrack.model.responses import RESPONSES
from railtrack.plotting.style import label, save


def main_effects(coded, responses, names, path, factor_names=None):
    """Mean response at the low and high level of every factor (factorial runs), in display units."""
    letters = list(coded.columns)
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, r in zip(axes[0], names):
        y = responses.loc[coded.index, r]
        if r in RESPONSES:
            y = RESPONSES[r].display(y)
        for i, f in enumerate(letters):
            lo, hi = y[coded[f] == -1].mean(), y[coded[f] == 1].mean()
            ax.plot([i - 0.3, i + 0.3], [lo, hi], "-o", ms=3)
        ax.set_xticks(range(len(letters)))
        ax.set_xticklabels([factor_names.get(f, f) if factor_names else f for f in letters], rotation=60, fontsize=7)
        ax.set_title(label(r), fontsize=8)
        ax.set_ylabel(RESPONSES[r].display_unit if r in RESPONSES else "")
    save(fig, path)


def half_normal(effects, names, path):
    """Half-normal plots of |effects| with Lenth's ME and SME."""
    fig, axes = plt.subplots(1, len(names), figsize=(3.4 * len(names), 3.4), squeeze=False)
    for ax, r in zip(axes[0], names):
        # the quantiles of the analysis (effects.csv), one per rank of |effect|
        e = effects[(effects.response == r) & (effects.kind != "mean")].sort_values("rank")
        ax.plot(e.abs_effect.values, e.half_normal_quantile.values, "o", ms=3)
        for _, row in e.head(4).iterrows():
            ax.annotate(row.term, (row.abs_effect, row.half_normal_quantile), fontsize=6)
        me, sme = e.lenth_me.iloc[0], e.lenth_sme.iloc[0]
        ax.axvline(me, color="C1", ls="--", lw=0.8, label="ME")
        ax.axvline(sme, color="C3", ls=":", lw=0.8, label="SME")
        ax.set_title(label(r), fontsize=8)
        ax.set_xlabel(f"|effect| [{RESPONSES[r].unit}]" if r in RESPONSES else "|effect|")
        ax.legend(fontsize=6)
    axes[0][0].set_ylabel("half-normal quantile")
    save(fig, path)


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
    ax.set_ylabel(label(response))
    ax.set_title(f"chain {chain}", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, path)


def predicted_vs_simulated(pvs, path):
    """Empirical function vs simulation at every design point."""
    names = list(dict.fromkeys(pvs.response))
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    for ax, r in zip(axes[0], names):
        d = pvs[pvs.response == r]
        ax.plot(d.simulated, d.predicted, "o", ms=3)
        lim = [min(d.simulated.min(), d.predicted.min()), max(d.simulated.max(), d.predicted.max())]
        ax.plot(lim, lim, color="0.5", lw=0.8)
        ax.set_title(label(r), fontsize=8)
        ax.set_xlabel("simulated")
    axes[0][0].set_ylabel("predicted")
    save(fig, path)
