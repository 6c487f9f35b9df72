"""Receptance of the finite-element track: the one direct frequency-response solve.

``H(omega) F = (K + i omega C - omega^2 M)^-1 F`` with the track's sparse mass, damping and
stiffness matrices (time factor ``e^{i omega t}``, ``w`` positive downwards). The modal
expansion (:meth:`railtrack.dynamics.modal.ModalBasis.receptance`), the exact dynamic-stiffness
comparison (:func:`railtrack.dynamics.exact.fe_receptance`) and the coupled wheel-track
receptance (:func:`railtrack.dynamics.resonance.coupled_receptance`) are checked against or
built on this function.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as sla


def receptance(track, omega, loads, rows=None) -> np.ndarray:
    """Displacements per unit load, ``(K + i omega C - omega^2 M)^-1 loads``, at each frequency.

    Parameters
    ----------
    track : TrackModel
        Anything with sparse ``K``, ``C``, ``M`` over the free DOFs.
    omega : float or array_like
        Angular frequencies [rad/s].
    loads : ndarray, shape (n_dof,) or (n_dof, n_loads)
        Load vector(s) over the free DOFs (e.g. :meth:`TrackModel.load_vector`) [N].
    rows : sequence of int, optional
        DOFs to keep (default all).

    Returns
    -------
    ndarray, complex, shape (n_omega, n_rows) or (n_omega, n_rows, n_loads)
        Displacements [m] (rotations [rad]) per unit load, one sparse LU factorisation per frequency.
    """
    F = np.asarray(loads).astype(complex)
    out = []
    for w in np.atleast_1d(omega):
        u = sla.splu((track.K + 1j * w * track.C - w**2 * track.M).tocsc()).solve(F)
        out.append(u if rows is None else u[rows])
    return np.array(out)
