"""Figure of the speed sweep: zone maxima against speed with the wheel-track critical speeds."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd

from railtrack.model.responses import MAIN_RESPONSES, RESPONSES
from railtrack.plotting.style import save


def speed_sweep(table: pd.DataFrame, resonance: pd.DataFrame, path):
    """Max sigma_A, sigma_B, sigma_C and contact force against speed, one line per point.

    Dashed lines: the critical speeds ``v = f_res S`` (sleeper-passing frequency at the
    coupled wheel-track resonance over a sleeper), dotted ``f_res S / 2`` (its second harmonic).
    """
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    colours = dict(zip(resonance["point"], plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for ax, name in zip(axes.flat, MAIN_RESPONSES):
        resp = RESPONSES[name]
        if name not in table:
            ax.text(0.5, 0.5, f"{name}: not available", ha="center", transform=ax.transAxes)
            continue
        for point, g in table.groupby("point", sort=False):
            ax.plot(g.speed_kmh, resp.display(g[name]), "o-", ms=3, color=colours.get(point), label=point)
        for _, r in resonance.iterrows():
            c = colours.get(r["point"])
            ax.axvline(r["critical_speed_sleeper_kmh"], color=c, ls="--", lw=0.8)
            ax.axvline(r["critical_speed_sleeper_kmh"] / 2, color=c, ls=":", lw=0.8)
        ax.set_ylabel(f"max {name.replace('_', ' ')} [{resp.display_unit}]")
        ax.set_title(resp.label, fontsize=9)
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
    save(fig, path)
