"""Analysis of a two-level design for any number of responses.

:func:`analyse` estimates, for every response column,

* the effect ``ybar(+) - ybar(-)`` and coefficient (effect / 2) of every
  contrast of the design: the main effects, every 2fi alias chain (labelled
  ``"AB=CF=DG"``; a clear 2fi is a chain of one) and the remaining
  higher-order contrasts (labelled by their lowest-order word, kind
  ``"higher-order"``).  Only the factorial runs are used.
* Lenth's PSE, ME and SME over *all* ``m = n_runs - 1`` contrasts (for the
  32-run 2^(8-3)_IV: 8 main + 20 2fi classes (7 aliased chains and 13 clear
  2fis) + 3 higher-order = 31), with significant effects marked and
  half-normal plot coordinates.
* a centre-point curvature check judged against Lenth's PSE.

Empirical functions (:class:`~railtrack.doe.empirical.EmpiricalFunction`) and
predicted-vs-simulated tables are built from the result.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .aliasing import AliasClass
from .design import FactorialDesign
from .empirical import EmpiricalFunction
from .errors import DesignError
from .lenth import LenthResult, lenth

__all__ = ["Analysis", "analyse", "EFFECT_COLUMNS", "CURVATURE_COLUMNS"]

EFFECT_COLUMNS = [
    "response",
    "term",
    "kind",
    "aliases",
    "representative",
    "effect",
    "coefficient",
    "abs_effect",
    "lenth_pse",
    "lenth_me",
    "lenth_sme",
    "significant_me",
    "significant_sme",
    "half_normal_quantile",
    "rank",
]

CURVATURE_COLUMNS = [
    "factorial_mean",
    "centre_mean",
    "difference",
    "relative_difference",
    "ss_curvature",
    "lenth_pse",
    "ratio_to_pse",
    "se_difference",
    "t_ratio",
    "threshold",
    "curvature_significant",
    "n_factorial",
    "n_centre",
    "pure_error_df",
    "pure_error_sd",
    "note",
]

_REL_TOL = 1e-12


def _numerically_zero(values: np.ndarray, y: np.ndarray) -> np.ndarray:
    scale = max(float(np.max(np.abs(y))) if y.size else 0.0, 1.0)
    return np.abs(values) <= _REL_TOL * scale


def _check_responses(design: FactorialDesign, responses: pd.DataFrame) -> pd.DataFrame:
    if isinstance(responses, pd.Series):
        responses = responses.to_frame()
    if not isinstance(responses, pd.DataFrame):
        raise DesignError("responses must be a pandas DataFrame indexed by run id")
    if "run" in responses.columns and responses.index.name != "run":
        responses = responses.set_index("run")
    responses = responses.copy()
    responses.index = responses.index.astype(str)
    if responses.index.has_duplicates:
        dup = sorted(set(responses.index[responses.index.duplicated()]))
        raise DesignError(f"responses have duplicated run ids: {', '.join(dup)}")
    known = set(design.run_ids)
    extra = [r for r in responses.index if r not in known]
    if extra:
        raise DesignError(
            f"responses have run ids not in the design: {', '.join(extra[:10])}"
            f"; the design has {design.run_ids[0]}..{design.factorial_runs[-1]}"
            + (f" and {', '.join(design.centre_runs)}" if design.centre_runs else "")
        )
    missing = [r for r in design.factorial_runs if r not in responses.index]
    if missing:
        raise DesignError(
            f"responses lack factorial run(s) {', '.join(missing[:10])}"
            f"{' ...' if len(missing) > 10 else ''}; all {design.n_runs} are "
            "needed for the effects"
        )
    if responses.shape[1] == 0:
        raise DesignError("responses have no response columns")
    bad = [c for c in responses.columns if not pd.api.types.is_numeric_dtype(responses[c])]
    if bad:
        raise DesignError(f"response column(s) {', '.join(map(str, bad))} are not numeric")
    fact = responses.loc[design.factorial_runs]
    if fact.isna().any().any():
        cols = [c for c in fact.columns if fact[c].isna().any()]
        raise DesignError(f"missing (NaN) factorial responses in {', '.join(map(str, cols))}")
    order = design.factorial_runs + [r for r in design.centre_runs if r in responses.index]
    return responses.loc[order].astype(float)


@dataclass
class Analysis:
    """Result of :func:`analyse`.

    Attributes
    ----------
    design : FactorialDesign
        The analysed design.
    responses : pandas.DataFrame
        Response values (factorial runs then the centre runs present).
    effects : pandas.DataFrame
        Tidy table, one row per response and term (columns
        :data:`EFFECT_COLUMNS`); the ``"mean"`` row carries the factorial mean
        as its coefficient.  ``effect`` = ybar(+) - ybar(-) of the term's
        representative column; ``coefficient`` = effect / 2.  Lenth columns
        are on the effect scale.  ``significant_me``/``significant_sme``:
        ``|effect| > ME`` / ``> SME`` (numerically zero effects never count).
        ``rank`` 1 is the largest |effect|; ``half_normal_quantile`` is
        ``Phi^-1(0.5 + 0.5 (i - 0.5) / m)`` for the i-th smallest |effect|.
    curvature : pandas.DataFrame
        One row per response (columns :data:`CURVATURE_COLUMNS`).
    lenth : dict of str to LenthResult
        Lenth statistics per response.
    terms : str or list
        Term selection used by :attr:`predicted_vs_simulated`.
    rule : str
        ``"me"`` or ``"sme"``: significance rule for ``terms="significant"``.
    """

    design: FactorialDesign
    responses: pd.DataFrame
    effects: pd.DataFrame
    curvature: pd.DataFrame
    lenth: dict[str, LenthResult]
    terms: str | list = "all"
    rule: str = "me"
    alpha: float = 0.05
    _classes: list[AliasClass] = field(default_factory=list, repr=False)

    @property
    def response_names(self) -> list[str]:
        """Names of the analysed responses."""
        return list(self.responses.columns)

    def effect_table(self, response: str) -> pd.DataFrame:
        """Rows of :attr:`effects` for one response, indexed by term."""
        self._check_response(response)
        return self.effects[self.effects["response"] == response].set_index("term")

    def significant_terms(
        self, response: str, rule: str | None = None, kinds: Sequence[str] = ("main", "2fi chain")
    ) -> list[str]:
        """Terms marked significant by ``rule`` (``"me"`` or ``"sme"``).

        Parameters
        ----------
        response : str
            Response name.
        rule : {"me", "sme"}, optional
            Default :attr:`rule`.
        kinds : sequence of str, optional
            Kinds considered (default main effects and 2fi chains).

        Returns
        -------
        list of str
        """
        rule = self._rule(rule)
        t = self.effect_table(response)
        sel = t[t["kind"].isin(list(kinds)) & t[f"significant_{rule}"]]
        return list(sel.index)

    def half_normal(self, response: str) -> pd.DataFrame:
        """Half-normal plot data: contrasts sorted by |effect| (ascending).

        Returns
        -------
        pandas.DataFrame
            Columns term, kind, abs_effect, half_normal_quantile,
            significant_me, significant_sme.
        """
        t = self.effect_table(response)
        t = t[t["kind"] != "mean"].sort_values("half_normal_quantile")
        return t.reset_index()[
            ["term", "kind", "abs_effect", "half_normal_quantile", "significant_me", "significant_sme"]
        ]

    def centre_values(self) -> dict[str, float]:
        """Mean centre-run response per response (NaN without centre runs)."""
        return {r: float(self.curvature.loc[r, "centre_mean"]) for r in self.response_names}

    def _rule(self, rule):
        rule = self.rule if rule is None else rule
        if rule not in ("me", "sme"):
            raise ValueError(f"rule must be 'me' or 'sme', got {rule!r}")
        return rule

    def _check_response(self, response):
        if response not in self.responses.columns:
            raise KeyError(f"unknown response {response!r}; analysed: {', '.join(map(str, self.responses.columns))}")

    def _lookup(self) -> tuple[dict, dict]:
        by_term = {c.term: c for c in self._classes}
        by_word = {}
        for c in self._classes:
            for s, m in c.members:
                by_word[mask_of_str(m, self.design.factors)] = (c, s)
        return by_term, by_word

    def empirical_function(
        self,
        response: str,
        terms: str | Sequence[str] = "significant",
        representatives: Mapping[str, str] | None = None,
        rule: str | None = None,
    ) -> EmpiricalFunction:
        """Empirical function ``y_hat(x)`` in coded units.

        Parameters
        ----------
        response : str
            Response name.
        terms : {"significant", "all", "main"} or list of str, optional
            ``"significant"``: main effects and 2fi chains marked significant
            by ``rule``; ``"all"``: every main effect and every 2fi chain;
            ``"main"``: main effects only; or a list of labels: main-effect
            letters, chain labels (``"AB=CF=DG"``), a member 2fi of a chain
            (``"CF"``: that chain, represented by CF), or a higher-order term
            label.
        representatives : dict of str to str, optional
            Chain label -> member 2fi whose product carries the chain
            coefficient.  Default: the first-listed 2fi of the chain.
        rule : {"me", "sme"}, optional
            Significance rule for ``"significant"`` (default :attr:`rule`).

        Returns
        -------
        EmpiricalFunction
            Intercept = mean of the factorial runs.  A chain estimates the sum
            of its aliased 2fis; attributing it to one representative is a
            modelling choice the data cannot make.
        """
        self._check_response(response)
        rule = self._rule(rule)
        table = self.effect_table(response)
        by_term, by_word = self._lookup()
        chosen: list[tuple[AliasClass, str, int]] = []  # class, representative, sign
        if isinstance(terms, str):
            if terms == "significant":
                labels = self.significant_terms(response, rule)
            elif terms == "all":
                labels = [c.term for c in self._classes if c.kind in ("main", "2fi chain")]
            elif terms == "main":
                labels = [c.term for c in self._classes if c.kind == "main"]
            else:
                labels = [terms]
        else:
            labels = list(terms)
        reps = dict(representatives or {})
        for label in labels:
            if label == "mean":
                continue
            if label in by_term:
                c = by_term[label]
                rep, sign = c.term.split("=")[0].lstrip("-"), 1
            elif label.lstrip("+-") in by_word:
                c, sign = by_word[label.lstrip("+-")]
                rep = label.lstrip("+-")
            else:
                raise KeyError(
                    f"unknown term {label!r} for response {response!r}; use a "
                    f"main-effect letter, a chain label like "
                    f"{next((c.term for c in self._classes if '=' in c.term), 'AB')!r}"
                    " or one of its 2fis"
                )
            if c.term in reps:
                want = reps[c.term].lstrip("+-")
                if want not in by_word or by_word[want][0] is not c:
                    raise KeyError(f"representative {reps[c.term]!r} is not a member of {c.term!r}")
                rep, sign = want, by_word[want][1]
            if any(c is o for o, _, _ in chosen):
                raise ValueError(f"term {label!r} selects alias class {c.term!r} twice")
            chosen.append((c, rep, sign))
        coefficients, representatives_out = {}, {}
        for c, rep, sign in chosen:
            coefficients[c.term] = sign * float(table.loc[c.term, "coefficient"])
            representatives_out[c.term] = rep
        intercept = float(table.loc["mean", "coefficient"])
        return EmpiricalFunction(
            response=str(response),
            intercept=intercept,
            coefficients=coefficients,
            representatives=representatives_out,
            factors=self.design.factors,
        )

    def predicted_vs_simulated_for(
        self, terms: str | Sequence[str] | None = None, representatives: Mapping[str, str] | None = None
    ) -> pd.DataFrame:
        """Predicted vs simulated at every design point (factorial and centre).

        Parameters
        ----------
        terms : see :meth:`empirical_function`; default :attr:`terms`.
        representatives : dict, optional
            Passed to :meth:`empirical_function`.

        Returns
        -------
        pandas.DataFrame
            Columns run, point ("factorial"/"centre"), response, simulated,
            predicted, residual (simulated - predicted).
        """
        terms = self.terms if terms is None else terms
        coded = self.design.coded.loc[self.responses.index]
        rows = []
        for resp in self.response_names:
            fn = self.empirical_function(resp, terms=terms, representatives=representatives)
            pred = fn(coded)
            for run in coded.index:
                sim = float(self.responses.loc[run, resp])
                rows.append(
                    {
                        "run": run,
                        "point": "centre" if run.startswith("c") else "factorial",
                        "response": resp,
                        "simulated": sim,
                        "predicted": float(pred[run]),
                        "residual": sim - float(pred[run]),
                    }
                )
        return pd.DataFrame(rows)

    @property
    def predicted_vs_simulated(self) -> pd.DataFrame:
        """:meth:`predicted_vs_simulated_for` with the default :attr:`terms`."""
        return self.predicted_vs_simulated_for()


def mask_of_str(mask: int, factors: Sequence[str]) -> str:
    """Unsigned word string of a mask (helper for lookups)."""
    return "".join(f for i, f in enumerate(factors) if mask >> i & 1)


def _effects_for(
    design: FactorialDesign, classes: list[AliasClass], name: str, y: np.ndarray, alpha: float
) -> tuple[list[dict], LenthResult]:
    N = design.n_runs
    X = np.column_stack([design._column(c.leader) for c in classes]).astype(float)
    effects = 2.0 * (X.T @ y) / N
    zero = _numerically_zero(effects, y)
    effects = np.where(zero, 0.0, effects)
    L = lenth(effects, alpha=alpha)
    m = len(classes)
    absf = np.abs(effects)
    order = sorted(range(m), key=lambda j: (-absf[j], j))
    rank = np.empty(m, dtype=int)
    for r, j in enumerate(order, start=1):
        rank[j] = r
    i_asc = m - rank + 1
    from scipy.special import ndtri  # = scipy.stats.norm.ppf, without importing scipy.stats

    q = ndtri(0.5 + 0.5 * (i_asc - 0.5) / m)
    rows = [
        {
            "response": name,
            "term": "mean",
            "kind": "mean",
            "aliases": "=".join(["I"] + design.defining_relation()),
            "representative": "I",
            "effect": np.nan,
            "coefficient": float(y.mean()),
            "abs_effect": np.nan,
            "lenth_pse": L.pse,
            "lenth_me": L.me,
            "lenth_sme": L.sme,
            "significant_me": False,
            "significant_sme": False,
            "half_normal_quantile": np.nan,
            "rank": np.nan,
        }
    ]
    for j, c in enumerate(classes):
        e = float(effects[j])
        rows.append(
            {
                "response": name,
                "term": c.term,
                "kind": c.kind,
                "aliases": c.aliases,
                "representative": mask_of_str(c.leader, design.factors),
                "effect": e,
                "coefficient": e / 2,
                "abs_effect": abs(e),
                "lenth_pse": L.pse,
                "lenth_me": L.me,
                "lenth_sme": L.sme,
                "significant_me": bool(abs(e) > L.me and not zero[j]),
                "significant_sme": bool(abs(e) > L.sme and not zero[j]),
                "half_normal_quantile": float(q[j]),
                "rank": float(rank[j]),
            }
        )
    return rows, L


def _curvature_for(y_f: np.ndarray, y_c: np.ndarray, L: LenthResult) -> dict:
    nF, nC = len(y_f), len(y_c)
    yF = float(y_f.mean())
    row = {"factorial_mean": yF, "n_factorial": nF, "n_centre": nC, "lenth_pse": L.pse, "pure_error_df": max(nC - 1, 0)}
    if nC == 0:
        row.update(
            centre_mean=np.nan,
            difference=np.nan,
            relative_difference=np.nan,
            ss_curvature=np.nan,
            ratio_to_pse=np.nan,
            se_difference=np.nan,
            t_ratio=np.nan,
            threshold=np.nan,
            curvature_significant=False,
            pure_error_sd=np.nan,
            note="no centre runs: curvature cannot be checked",
        )
        return row
    yC = float(y_c.mean())
    diff = yF - yC
    if _numerically_zero(np.array([diff]), np.concatenate([y_f, y_c]))[0]:
        diff = 0.0
    # PSE estimates the standard error of an effect, 2 sigma / sqrt(nF), hence
    # sigma_hat = PSE sqrt(nF) / 2 and se(ybar_F - ybar_C) = sigma_hat sqrt(1/nF + 1/nC).
    se = L.pse / 2 * np.sqrt(1 + nF / nC)
    threshold = L.t_me * se
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = diff / L.pse if L.pse > 0 else (0.0 if diff == 0 else np.inf * np.sign(diff))
        t_ratio = diff / se if se > 0 else (0.0 if diff == 0 else np.inf * np.sign(diff))
    if nC == 1:
        note = "single centre run: no pure error; judged against Lenth's PSE"
    else:
        note = (
            f"{nC} centre runs: {nC - 1} pure-error df (a deterministic simulation "
            "repeats itself, so their spread is zero); judged against Lenth's PSE"
        )
    row.update(
        centre_mean=yC,
        difference=diff,
        relative_difference=diff / yC if yC != 0 else np.nan,
        ss_curvature=nF * nC * diff**2 / (nF + nC),
        ratio_to_pse=float(ratio),
        se_difference=float(se),
        t_ratio=float(t_ratio),
        threshold=float(threshold),
        curvature_significant=bool(abs(diff) > threshold and diff != 0),
        pure_error_sd=float(np.std(y_c, ddof=1)) if nC > 1 else np.nan,
        note=note,
    )
    return row


def analyse(
    design: FactorialDesign, responses: pd.DataFrame, terms: str | list = "all", rule: str = "me", alpha: float = 0.05
) -> Analysis:
    """Effects, Lenth's test, curvature check and empirical functions.

    Parameters
    ----------
    design : FactorialDesign
        The design that was run.
    responses : pandas.DataFrame
        Indexed by run id (``"r01"``.., ``"c1"``..; or with a ``run`` column),
        one numeric column per response.  All factorial runs are required;
        centre runs are optional.
    terms : {"all", "significant", "main"} or list, optional
        Term selection of :attr:`Analysis.predicted_vs_simulated` (default
        ``"all"``: every main effect and 2fi chain).
    rule : {"me", "sme"}, optional
        Significance rule for ``terms="significant"``.
    alpha : float, optional
        Level of Lenth's ME/SME and of the curvature check.

    Returns
    -------
    Analysis

    Notes
    -----
    Effects use the factorial runs only.  Lenth's method uses all ``n_runs - 1``
    contrasts, including higher-order ones.

    Curvature: ``difference = ybar_F - ybar_C``.  With Lenth's PSE as the
    standard error of an effect (``2 sigma / sqrt(n_F)``),
    ``se_difference = PSE / 2 * sqrt(1 + n_F / n_C)``; the curvature is flagged
    when ``|difference| > t(1 - alpha/2; m/3) * se_difference`` (the ME rule
    applied to the curvature contrast).  ``ratio_to_pse`` is simply
    ``difference / PSE``.  With one centre run there is no pure error (and a
    deterministic simulation would give zero pure error anyway).
    """
    if rule not in ("me", "sme"):
        raise ValueError(f"rule must be 'me' or 'sme', got {rule!r}")
    resp = _check_responses(design, responses)
    classes = design.alias_classes()
    if len(classes) < 2:
        raise DesignError("the design has fewer than two contrasts; nothing to analyse")
    rows, lenths, curv = [], {}, {}
    for name in resp.columns:
        y_f = resp.loc[design.factorial_runs, name].to_numpy(dtype=float)
        y_c = resp.loc[[r for r in design.centre_runs if r in resp.index], name].to_numpy(dtype=float)
        y_c = y_c[~np.isnan(y_c)]
        r, L = _effects_for(design, classes, name, y_f, alpha)
        rows += r
        lenths[name] = L
        curv[name] = _curvature_for(y_f, y_c, L)
    effects = pd.DataFrame(rows, columns=EFFECT_COLUMNS)
    curvature = pd.DataFrame.from_dict(curv, orient="index")[CURVATURE_COLUMNS]
    curvature.index.name = "response"
    return Analysis(
        design=design,
        responses=resp,
        effects=effects,
        curvature=curvature,
        lenth=lenths,
        terms=terms,
        rule=rule,
        alpha=alpha,
        _classes=classes,
    )
