"""Figure of the alias check: the fraction's effect estimates split into their full-factorial members."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from railtrack.plotting.style import save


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
    save(fig, path)
