"""The wheel-track resonance a moving wheel passes (the physics of the speed sweep).

On a smooth rail the only excitation of the moving wheel is the periodic support of
the rail: the track receptance under the wheel varies with the position between
sleepers, so the wheel is excited parametrically at the sleeper-passing frequency
``f_s = v / S`` (and its harmonics). The response grows when ``f_s`` (or ``2 f_s``,
...) meets the resonance of the wheel mass on the track, estimated here from the
coupled receptance at a point load,

    alpha_c(omega) = alpha(omega) / (1 - M_a omega^2 alpha(omega)),
    alpha(omega) = N^T (K + i omega C - omega^2 M)^-1 N + 1 / k_contact,

``alpha`` the FE point receptance of the rail (over a sleeper or at midspan, in the
middle of the evaluated zone) plus the contact flexibility linearised at the static
load (Hertz: ``k = 1.5 C_H^(2/3) F_0^(1/3)``). Its peak ``f_res`` gives the critical
speed ``v = f_res S`` where the sleeper-passing frequency hits it. The sweep's models
at other speeds are made in :mod:`railtrack.study.speed_sweep`.
"""

from __future__ import annotations

import numpy as np

from railtrack.dynamics.contact import contact_stiffness
from railtrack.model.typed import Model
from railtrack.track.assembly import TrackModel
from railtrack.track.receptance import receptance

__all__ = ["contact_stiffness", "coupled_receptance", "wheel_track_resonance"]


def coupled_receptance(model: Model, x: float, frequencies) -> tuple[np.ndarray, np.ndarray]:
    """Rail point receptance at ``x`` and the coupled wheel-track receptance [m/N].

    Returns
    -------
    alpha_track, alpha_coupled : ndarray, complex
        ``N^T H(omega) N`` of the FE track at ``x`` (no contact), and
        ``(alpha + 1/k_c) / (1 - M_a omega^2 (alpha + 1/k_c))``.
    """
    track = TrackModel(model)
    f = np.asarray(frequencies, dtype=float)
    omega = 2 * np.pi * f
    N = track.load_vector(x)
    alpha = receptance(track, omega, N) @ N
    w = model.wheel
    a = alpha + 1.0 / contact_stiffness(w)
    return alpha, a / (1.0 - w.mass * omega**2 * a)


def _peak(model, x, f_min, f_max, df):
    f = np.arange(f_min, f_max + 0.5 * df, df)
    _, H = coupled_receptance(model, x, f)
    i = int(np.argmax(np.abs(H)))
    lo, hi = f[max(i - 1, 0)], f[min(i + 1, len(f) - 1)]
    fine = np.linspace(lo, hi, 41)
    alpha, Hf = coupled_receptance(model, x, fine)
    j = int(np.argmax(np.abs(Hf)))
    return float(fine[j]), float(np.abs(Hf[j])), float(np.abs(H[0]))


def wheel_track_resonance(model: Model, f_min: float = 2.0, f_max: float = 400.0, df: float = 1.0) -> dict:
    """Peak of the coupled wheel-track receptance over a sleeper and at midspan.

    The positions are the middle sleeper of the evaluated zone and the midspan of the
    bay after it. Returns frequencies [Hz], peak and quasi-static coupled receptances
    [m/N], the sleeper spacing [m] and the critical speeds ``f_res S`` [km/h].
    """
    e = model.evaluation
    S = model.track.sleeper_spacing
    j = (e.first_sleeper + e.last_sleeper) // 2
    out = {"sleeper_spacing": float(S)}
    for name, x in (("sleeper", j * S), ("midspan", (j + 0.5) * S)):
        f_res, peak, static = _peak(model, x, f_min, f_max, df)
        out[f"f_res_{name}_hz"] = f_res
        out[f"receptance_peak_{name}"] = peak
        out[f"receptance_static_{name}"] = static
        out[f"critical_speed_{name}_kmh"] = f_res * S * 3.6
    return out
