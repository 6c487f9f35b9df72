"""Plane Timoshenko beam element (two nodes, DOFs [w1, psi1, w2, psi2]).

Interdependent interpolation (Friedman & Kosmatka, Comput. Struct. 47 (1993) 473):
the shape functions solve the static homogeneous Timoshenko equations, so the element
gives exact nodal displacements for nodal loads. Setting the shear parameter to zero
gives the Euler-Bernoulli Hermite element. Displacement ``w`` is positive downwards
(in the direction of the wheel load) and ``psi`` is the section rotation (= dw/dx
for Euler-Bernoulli).
"""

from __future__ import annotations

import numpy as np

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)
_GAUSS_XI = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def shear_parameter(EI: float, kGA: float, length: float) -> float:
    """Phi = 12 EI / (kappa G A L^2); zero for an Euler-Bernoulli beam (kGA = inf)."""
    if not np.isfinite(kGA):
        return 0.0
    return 12.0 * EI / (kGA * length**2)


def shape_functions(xi, length: float, phi: float):
    """Displacement and rotation shape functions and their x-derivatives.

    Parameters
    ----------
    xi : array_like
        Local coordinate x / L in [0, 1].
    length : float
        Element length L [m].
    phi : float
        Shear parameter from :func:`shear_parameter`.

    Returns
    -------
    Nw, dNw, d2Nw, Npsi, dNpsi : ndarray, shape (..., 4)
        w = Nw . d, w' = dNw . d, w'' = d2Nw . d, psi = Npsi . d, psi' = dNpsi . d.
    """
    xi = np.asarray(xi, dtype=float)[..., None]
    L = length
    c = 1.0 / (1.0 + phi)
    one = np.ones_like(xi)
    zero = np.zeros_like(xi)
    Nw = c * np.concatenate(
        [
            2 * xi**3 - 3 * xi**2 - phi * xi + 1 + phi,
            L * (xi**3 - (2 + phi / 2) * xi**2 + (1 + phi / 2) * xi),
            -2 * xi**3 + 3 * xi**2 + phi * xi,
            L * (xi**3 - (1 - phi / 2) * xi**2 - (phi / 2) * xi),
        ],
        axis=-1,
    )
    dNw = (c / L) * np.concatenate(
        [
            6 * xi**2 - 6 * xi - phi * one,
            L * (3 * xi**2 - (4 + phi) * xi + (1 + phi / 2) * one),
            -6 * xi**2 + 6 * xi + phi * one,
            L * (3 * xi**2 - (2 - phi) * xi - (phi / 2) * one),
        ],
        axis=-1,
    )
    d2Nw = (c / L**2) * np.concatenate(
        [12 * xi - 6 * one, L * (6 * xi - (4 + phi) * one), -12 * xi + 6 * one, L * (6 * xi - (2 - phi) * one)],
        axis=-1,
    )
    Npsi = c * np.concatenate(
        [
            (6 / L) * (xi**2 - xi),
            3 * xi**2 - (4 + phi) * xi + (1 + phi) * one,
            (6 / L) * (-(xi**2) + xi),
            3 * xi**2 - (2 - phi) * xi + zero,
        ],
        axis=-1,
    )
    dNpsi = (c / L) * np.concatenate(
        [(6 / L) * (2 * xi - one), 6 * xi - (4 + phi) * one, (6 / L) * (-2 * xi + one), 6 * xi - (2 - phi) * one],
        axis=-1,
    )
    return Nw, dNw, d2Nw, Npsi, dNpsi


def element_matrices(length, EI, kGA, rhoA, rhoI, k_found=0.0, c_found=0.0):
    """Consistent element matrices of a Timoshenko beam on a Winkler foundation.

    Parameters
    ----------
    length : float
        Element length [m].
    EI : float
        Bending stiffness [N m^2].
    kGA : float
        Shear stiffness kappa*G*A [N]; ``numpy.inf`` for Euler-Bernoulli.
    rhoA, rhoI : float
        Mass per length [kg/m] and rotary inertia per length [kg m]; rhoI = 0 drops rotary inertia.
    k_found, c_found : float
        Winkler foundation stiffness [N/m per m] and viscous damping [N s/m per m].

    Returns
    -------
    K, M, Kf, Cf : ndarray, shape (4, 4)
        Beam stiffness, mass, foundation stiffness and foundation damping matrices.
    """
    phi = shear_parameter(EI, kGA, length)
    Nw, dNw, _, Npsi, dNpsi = shape_functions(_GAUSS_XI, length, phi)
    w = _GAUSS_W * length
    bend = np.einsum("g,gi,gj->ij", w, dNpsi, dNpsi) * EI
    if phi > 0:
        gamma = dNw - Npsi
        bend = bend + np.einsum("g,gi,gj->ij", w, gamma, gamma) * kGA
    NwNw = np.einsum("g,gi,gj->ij", w, Nw, Nw)
    M = rhoA * NwNw + rhoI * np.einsum("g,gi,gj->ij", w, Npsi, Npsi)
    return bend, M, k_found * NwNw, c_found * NwNw


def closed_form_stiffness(length, EI, kGA):
    """Closed-form Timoshenko element stiffness (for verification of the quadrature)."""
    L = length
    phi = shear_parameter(EI, kGA, L)
    return (EI / ((1 + phi) * L**3)) * np.array(
        [
            [12, 6 * L, -12, 6 * L],
            [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
            [-12, -6 * L, 12, -6 * L],
            [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2],
        ]
    )
