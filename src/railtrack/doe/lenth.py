"""Lenth's (1989) pseudo standard error for unreplicated two-level designs.

With ``m`` contrasts (effects) ``c_j``:

* ``s0 = 1.5 * median |c_j|``
* ``PSE = 1.5 * median { |c_j| : |c_j| < 2.5 s0 }``
* ``ME = t(1 - alpha/2; d) * PSE`` (margin of error, individual)
* ``SME = t(gamma; d) * PSE`` with ``gamma = (1 + (1 - alpha)^(1/m)) / 2``
  (simultaneous margin of error), ``d = m / 3`` degrees of freedom.

Reference: R. V. Lenth, "Quick and easy analysis of unreplicated factorials",
Technometrics 31 (1989) 469-473.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LenthResult", "lenth"]


@dataclass(frozen=True)
class LenthResult:
    """Lenth's statistics for one set of contrasts (all on the effect scale).

    Attributes
    ----------
    m : int
        Number of contrasts.
    df : float
        ``m / 3``.
    s0 : float
        Initial scale, ``1.5 * median|c|``.
    pse : float
        Pseudo standard error.
    t_me, t_sme : float
        t quantiles for ME and SME.
    gamma : float
        Probability level of the SME quantile.
    me, sme : float
        Margin of error and simultaneous margin of error.
    alpha : float
        Level.
    """

    m: int
    df: float
    s0: float
    pse: float
    t_me: float
    t_sme: float
    gamma: float
    me: float
    sme: float
    alpha: float


def lenth(effects, alpha: float = 0.05) -> LenthResult:
    """Lenth's PSE, ME and SME of a set of contrasts.

    Parameters
    ----------
    effects : array_like
        The ``m`` estimated effects (``ybar+ - ybar-``), all contrasts of the
        design except the mean.
    alpha : float, optional
        Level (default 0.05).

    Returns
    -------
    LenthResult

    Raises
    ------
    ValueError
        If fewer than two contrasts are given or they are not finite.

    Notes
    -----
    The trimming uses a strict inequality ``|c| < 2.5 s0`` as in Lenth (1989).
    If every contrast is zero, PSE = ME = SME = 0.
    """
    c = np.abs(np.asarray(effects, dtype=float).ravel())
    if c.size < 2:
        raise ValueError("Lenth's method needs at least two contrasts")
    if not np.all(np.isfinite(c)):
        raise ValueError("effects must be finite")
    if not 0 < alpha < 1:
        raise ValueError(f"alpha must be in (0, 1), got {alpha}")
    m = int(c.size)
    s0 = 1.5 * float(np.median(c))
    kept = c[c < 2.5 * s0]
    pse = 1.5 * float(np.median(kept)) if kept.size else 0.0
    df = m / 3.0
    # Student t quantiles from scipy.special: the same function as scipy.stats.t.ppf, without the
    # 0.8 s import of scipy.stats on the study's analysis path
    from scipy.special import stdtrit

    t_me = float(stdtrit(df, 1 - alpha / 2))
    gamma = (1 + (1 - alpha) ** (1.0 / m)) / 2
    t_sme = float(stdtrit(df, gamma))
    return LenthResult(
        m=m, df=df, s0=s0, pse=pse, t_me=t_me, t_sme=t_sme, gamma=gamma, me=t_me * pse, sme=t_sme * pse, alpha=alpha
    )
