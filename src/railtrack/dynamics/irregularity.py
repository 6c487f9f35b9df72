"""Vertical rail irregularities and wheel out-of-roundness seen by the contact.

Both enter the contact through the constraint equations (paper eqs 5-6): the wheel-rail
approach becomes ``x_a - w(X) - r(t)`` with

    r(t) = z_rail(X(t)) + e_wheel(s(t)),

z_rail the rail-top dip (downwards positive, as the deflection w) at the wheel position
X and e_wheel the loss of wheel radius at the contact point, s = X - X_0 the rolled
distance. A dip or a flat lets the wheel fall; a bump pushes it up.
"""

from __future__ import annotations

import numpy as np

from railtrack.model.typed import Model

#: one-sided vertical track-profile spectra S(Omega) = A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))
#: [m^2/(rad/m)], Omega in rad/m (German high-speed spectra, as used by Zhai et al. 2004)
SPECTRA = {
    "german_low": {"A": 4.032e-7, "omega_c": 0.8246, "omega_r": 0.0206},
    "german_high": {"A": 1.080e-6, "omega_c": 0.8246, "omega_r": 0.0206},
}


def spectrum(name: str, omega):
    """One-sided PSD of the vertical profile [m^2 / (rad/m)] at spatial frequencies omega [rad/m]."""
    p = SPECTRA[name]
    om = np.asarray(omega, dtype=float)
    return p["A"] * p["omega_c"] ** 2 / ((om**2 + p["omega_r"] ** 2) * (om**2 + p["omega_c"] ** 2))


def random_profile(name: str, x, min_wavelength: float, max_wavelength: float, seed: int, n_waves: int = 400):
    """A stationary random profile of a spectrum: a sum of cosines with random phases.

    The wavelength band [min_wavelength, max_wavelength] is split into ``n_waves`` equal
    bands of spatial frequency; each band contributes a cosine of amplitude
    sqrt(2 S(Omega) dOmega), so the profile variance equals the band integral of S.
    """
    om = np.linspace(2 * np.pi / max_wavelength, 2 * np.pi / min_wavelength, n_waves + 1)
    mid = 0.5 * (om[:-1] + om[1:])
    amp = np.sqrt(2.0 * spectrum(name, mid) * np.diff(om))
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, n_waves)
    return np.cos(np.multiply.outer(np.asarray(x, dtype=float), mid) + phase) @ amp


def rail_profile(model: Model, x):
    """Rail-top dip z(x) [m] (downwards positive) of ``model.irregularity`` at positions x."""
    irr = model.irregularity
    x = np.asarray(x, dtype=float)
    kind = irr.kind
    if kind == "none":
        return np.zeros_like(x)
    if kind == "sinusoidal":
        # whole wavelengths of a (1 - cos) dip starting at `start`, so the profile is smooth at both ends
        s = x - irr.start
        inside = (s >= 0) & (s <= irr.wavelength * irr.n_wavelengths)
        return np.where(inside, 0.5 * irr.amplitude * (1 - np.cos(2 * np.pi * s / irr.wavelength)), 0.0)
    if kind == "random":
        return random_profile(irr.spectrum, x, irr.min_wavelength, irr.max_wavelength, irr.seed)
    if kind == "profile":  # the samples read from irregularity.file when the model was parsed
        data = irr.samples
        return np.interp(x, data[:, 0], data[:, 1], left=0.0, right=0.0)
    raise AssertionError(kind)


def wheel_flat(model: Model, rolled):
    """Loss of wheel radius e(s) [m] of a rounded flat at rolled distance s.

    A flat of length l on a wheel of radius R has the depth d = l^2 / (16 R); worn
    (rounded) it is e = d/2 (1 - cos(2 pi u / l)) over the flat, u the distance from its
    start, repeating once per wheel circumference.
    """
    w = model.wheel
    l = w.flat_length
    if l == 0:
        return np.zeros_like(np.asarray(rolled, dtype=float))
    R = w.radius
    depth = l * l / (16.0 * R)
    u = np.mod(np.asarray(rolled, dtype=float) - w.flat_start, 2 * np.pi * R)
    return np.where(u <= l, 0.5 * depth * (1 - np.cos(2 * np.pi * u / l)), 0.0)


def contact_irregularity(model: Model, x, x_start: float):
    """r(t) = rail dip at the wheel + wheel radius loss at the contact [m]."""
    return rail_profile(model, x) + wheel_flat(model, np.asarray(x) - x_start)
