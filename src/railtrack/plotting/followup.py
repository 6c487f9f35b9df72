"""Figure of the follow-up: the quadratic surfaces against the follow-up runs."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from railtrack.plotting.style import save


def followup(table: pd.DataFrame, pvs: pd.DataFrame, functions: dict, path):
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
    save(fig, path)
