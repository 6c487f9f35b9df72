"""Check a fraction's alias assumptions against the full factorial.

With the responses of all ``2^k`` runs, the saturated model
``y = b0 + sum_w b_w x_w`` (one term per effect word ``w``) fits exactly, so every
effect ``e_w = 2 b_w`` of the full factorial is known.  On the runs of a regular
fraction with defining relation ``I = s_1 d_1 = s_2 d_2 = ...`` the column of ``w d``
equals ``s_d`` times that of ``w``, so the fraction's estimate of the contrast led by
``w`` is exactly

    estimate(w) = sum over the alias class of w of  sign_m * e_m

(signs relative to the leader, as in :class:`~railtrack.doe.aliasing.AliasClass`).
The fraction's assumption is that the members of order three and more are
negligible; :func:`alias_comparison` splits every class into its main-effect,
two-factor and higher-order parts and checks the identity numerically.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd

from .design import FactorialDesign
from .errors import DesignError
from .words import signed_word_str, word_length, word_sort_key, word_str

__all__ = ["full_effects", "fraction_responses", "alias_comparison", "chain_members", "ORDER_NAMES"]

ORDER_NAMES = {1: "main", 2: "2fi", 3: "3fi"}


def _kind(order: int) -> str:
    return ORDER_NAMES.get(order, f"{order}fi")


def full_effects(full: FactorialDesign, responses: pd.DataFrame) -> pd.DataFrame:
    """All ``2^k - 1`` effects of a full factorial (plus the mean).

    Parameters
    ----------
    full : FactorialDesign
        A full two-level factorial (no generators).
    responses : pandas.DataFrame
        Indexed by the design's run ids, one column per response; every
        factorial run is needed.

    Returns
    -------
    pandas.DataFrame
        Index ``word`` (``"mean"``, then ``"A"``, ..., ``"AB"``, ..., sorted by order
        then letters), columns ``order``, ``kind`` (``main``, ``2fi``, ``3fi``,
        ``4fi``, ...) and one column per response: the effect
        ``ybar(+) - ybar(-)`` (for ``"mean"``: the grand mean).
    """
    if full.n_generators:
        raise DesignError(f"{full.name} is a fraction; full_effects needs the full factorial")
    runs = full.factorial_runs
    missing = [r for r in runs if r not in responses.index]
    if missing:
        raise DesignError(f"responses lack {len(missing)} full-factorial run(s), e.g. {missing[:5]}")
    Y = responses.loc[runs].to_numpy(dtype=float)
    k, N = full.n_factors, full.n_runs
    masks = sorted(range(1, 2**k), key=word_sort_key)
    X = np.column_stack([full._column(m) for m in masks]).astype(float)
    E = 2.0 * (X.T @ Y) / N
    out = pd.DataFrame(
        E, columns=list(responses.columns), index=pd.Index([word_str(m, full.factors) for m in masks], name="word")
    )
    out.insert(0, "kind", [_kind(word_length(m)) for m in masks])
    out.insert(0, "order", [word_length(m) for m in masks])
    mean = pd.DataFrame([[0, "mean", *Y.mean(axis=0)]], columns=out.columns, index=pd.Index(["mean"], name="word"))
    return pd.concat([mean, out])


def fraction_responses(fraction: FactorialDesign, full: FactorialDesign, responses: pd.DataFrame) -> pd.DataFrame:
    """The full factorial's responses at the fraction's factorial points, under the fraction's run ids."""
    if tuple(fraction.factors) != tuple(full.factors):
        raise DesignError("fraction and full factorial must have the same factors")
    key = {tuple(int(v) for v in row): run for run, row in full.coded.loc[full.factorial_runs].iterrows()}
    rows = {}
    for run, row in fraction.coded.loc[fraction.factorial_runs].iterrows():
        rows[run] = key[tuple(int(v) for v in row)]
    out = responses.loc[list(rows.values())].copy()
    out.index = pd.Index(list(rows), name="run")
    return out


def chain_members(fraction: FactorialDesign, effects: pd.DataFrame, responses: Sequence[str]) -> pd.DataFrame:
    """Every member of every alias class of the fraction with its full-factorial effect.

    Returns
    -------
    pandas.DataFrame
        Columns ``response``, ``term`` (the fraction's contrast label), ``class_kind``,
        ``member`` (signed word relative to the leader), ``order``, ``kind``,
        ``sign``, ``full_effect`` and ``contribution = sign * full_effect``.
        The class of the mean lists the defining words (``term`` ``"mean"``,
        contributions on the coefficient scale: ``sign * effect / 2``).
    """
    rows = []
    factors = fraction.factors
    for r in responses:
        rows.append(
            {
                "response": r,
                "term": "mean",
                "class_kind": "mean",
                "member": "I",
                "order": 0,
                "kind": "mean",
                "sign": 1,
                "full_effect": float(effects.loc["mean", r]),
                "contribution": float(effects.loc["mean", r]),
            }
        )
        for s, m in fraction._words:
            e = float(effects.loc[word_str(m, factors), r])
            rows.append(
                {
                    "response": r,
                    "term": "mean",
                    "class_kind": "mean",
                    "member": signed_word_str(s, m, factors),
                    "order": word_length(m),
                    "kind": _kind(word_length(m)),
                    "sign": s,
                    "full_effect": e,
                    "contribution": s * e / 2.0,
                }
            )
        for c in fraction.alias_classes():
            for s, m in c.members:
                e = float(effects.loc[word_str(m, factors), r])
                rows.append(
                    {
                        "response": r,
                        "term": c.term,
                        "class_kind": c.kind,
                        "member": signed_word_str(s, m, factors),
                        "order": word_length(m),
                        "kind": _kind(word_length(m)),
                        "sign": s,
                        "full_effect": e,
                        "contribution": s * e,
                    }
                )
    return pd.DataFrame(rows)


def alias_comparison(
    fraction: FactorialDesign,
    effects: pd.DataFrame,
    fraction_effects: pd.DataFrame | None = None,
    responses: Sequence[str] | None = None,
) -> pd.DataFrame:
    """One row per response and contrast of the fraction: estimate against its aliased effects.

    Parameters
    ----------
    fraction : FactorialDesign
        The regular fraction (e.g. the study's 2^(8-3)).
    effects : pandas.DataFrame
        :func:`full_effects` of the full factorial over the same factors.
    fraction_effects : pandas.DataFrame, optional
        The fraction's own effect table (:func:`railtrack.doe.analyse` on the
        fraction's runs: columns ``response``, ``term``, ``effect``, ``coefficient``).
        Without it the estimate is the sum of the aliased effects.
    responses : sequence of str, optional
        Responses to compare (default: all response columns of ``effects``).

    Returns
    -------
    pandas.DataFrame
        Columns ``response``, ``term``, ``kind``, ``n_members``, ``estimate`` (the
        fraction's), ``leader_effect`` (full effect of the leading word), ``main_sum``,
        ``two_factor_sum``, ``higher_order_sum`` (signed sums of the members of order
        1, 2 and >= 3), ``aliased_sum`` (all members), ``identity_error``
        (``estimate - aliased_sum``), ``largest_member``, ``largest_effect`` (the
        member with the largest |contribution|), ``largest_share`` (its share of
        ``sum |contribution|``), ``higher_order_share``
        (``|higher_order_sum| / |estimate|``) and ``members``
        (``"AB:+1.2e+05 CF:-3e+03 ..."``, members of order <= 2 only).
        The ``mean`` row compares the fraction mean with the full mean plus the
        defining words' coefficients (effect / 2).
    """
    responses = list(responses) if responses is not None else [c for c in effects.columns if c not in ("order", "kind")]
    members = chain_members(fraction, effects, responses)
    est = None
    if fraction_effects is not None:
        est = fraction_effects.set_index(["response", "term"])
    rows = []
    for (r, term), g in members.groupby(["response", "term"], sort=False):
        contrib = g["contribution"].to_numpy()
        order = g["order"].to_numpy()
        total = float(contrib.sum())
        if term == "mean":
            main = float(contrib[order == 0].sum())
            two = float(contrib[(order >= 1) & (order <= 2)].sum())
        else:
            main = float(contrib[order == 1].sum())
            two = float(contrib[order == 2].sum())
        higher = float(contrib[order >= 3].sum())
        if est is not None:
            col = "coefficient" if term == "mean" else "effect"
            estimate = float(est.loc[(r, term), col])
        else:
            estimate = total
        j = int(np.argmax(np.abs(contrib)))
        abs_sum = float(np.abs(contrib).sum())
        low = g[g["order"] <= 2]
        rows.append(
            {
                "response": r,
                "term": term,
                "kind": g["class_kind"].iloc[0],
                "n_members": len(g),
                "estimate": estimate,
                "leader_effect": float(g["full_effect"].iloc[0]),
                "main_sum": main,
                "two_factor_sum": two,
                "higher_order_sum": higher,
                "aliased_sum": total,
                "identity_error": estimate - total,
                "largest_member": g["member"].iloc[j],
                "largest_effect": float(contrib[j]),
                "largest_share": float(abs(contrib[j]) / abs_sum) if abs_sum > 0 else float("nan"),
                "higher_order_share": float(abs(higher) / abs(estimate)) if estimate != 0 else float("nan"),
                "members": " ".join(f"{m}:{c:+.4g}" for m, c in zip(low["member"], low["contribution"])),
            }
        )
    return pd.DataFrame(rows)
