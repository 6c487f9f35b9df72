"""Figure of the track's rail receptance: exact dynamic stiffness (paper eq. 2) against the FE model."""

from __future__ import annotations

import matplotlib.pyplot as plt

from railtrack.dynamics.exact import receptance_comparison
from railtrack.plotting.style import save


def plot_receptance_comparison(
    model, path, f_max=3000.0, n_freq=600, meshes=((4, 2), (16, 8)), sleeper=None, f_min=5.0
):
    """Figure: |rail receptance| exact (eq. 2) vs FE for two mesh densities, 0 to f_max.

    Two points near the middle of the track: over sleeper ``sleeper`` (1-based; default
    the middle one) and midway between it and the next. The Timoshenko (or Euler, per
    the rail theory) pinned-pinned frequency is marked. The lower panels show the
    relative difference |H_FE - H_exact| / |H_exact|. ``model`` is the parsed model (railtrack.model.typed.Model); the arguments are those of
    :func:`railtrack.dynamics.exact.receptance_comparison`; ``path`` is the output PNG.

    Returns
    -------
    dict
        The receptances drawn (see :func:`railtrack.dynamics.exact.receptance_comparison`).
    """
    out = receptance_comparison(model, f_max, n_freq, meshes, sleeper, f_min)
    f, H_ex, H_fe, f_pp, points, j, ex = (
        out[k] for k in ("frequency", "exact", "fe", "f_pp", "points", "sleeper", "track")
    )
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1.4]})
    styles = ["--", ":", "-."]
    for c, (p, label) in enumerate(
        zip(points, (f"over sleeper {j} (x = {points[0]:.3g} m)", f"midspan (x = {points[1]:.3g} m)"))
    ):
        ax, axd = axes[0, c], axes[1, c]
        ax.semilogy(f, abs(H_ex[:, c]), "k-", lw=1.6, label="exact dynamic stiffness")
        for i, (m, H) in enumerate(H_fe.items()):
            ax.semilogy(f, abs(H[:, c]), styles[i % 3], lw=1.2, label=f"FE {m[0]} el./bay, {m[1]} el./segment")
            axd.semilogy(f, abs(H[:, c] - H_ex[:, c]) / abs(H_ex[:, c]), styles[i % 3], lw=1.0)
        for a_ in (ax, axd):
            a_.axvline(f_pp, color="tab:red", lw=0.8, alpha=0.7)
        ax.text(f_pp, ax.get_ylim()[1], f" pinned-pinned {f_pp:.0f} Hz", color="tab:red", va="top", fontsize=8)
        ax.set_title(label, fontsize=10)
        ax.set_ylabel("|receptance| [m/N]")
        axd.set_ylabel("rel. difference")
        axd.set_xlabel("frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        axd.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="lower left")
    r = ex.params.rail
    fig.suptitle(
        f"Rail receptance, {ex.n_bays} bays, S = {ex.spacing:g} m, {ex.rail.name} ({r.theory}), "
        f"pad {ex.params.pad.stiffness:.3g} N/m",
        fontsize=11,
    )
    save(fig, path, dpi=130)
    return out
