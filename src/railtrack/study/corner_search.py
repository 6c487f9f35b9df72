"""The best corner of the 2^k found with the simulator: a local search that flips one factor at a time.

For each criterion (each stress, and the largest stress / centre value) the search starts at the corner
the empirical functions predict best, whose confirmation run is already there. Each round, every
criterion still searching asks for the runs of its current corner's k neighbours (one factor flipped)
that nobody has run yet; the rounds' runs are one batch of parallel solver jobs. When all neighbours are
known the criterion moves to the best of them if that one is better, else it stops: no single flip
improves its corner. The corners already simulated (the design's factorial runs, the confirmation runs,
other criteria's searches) cost nothing.

:func:`search_round` is one round on a JSON-ready state; the workflow (``workflow/rules/corners.smk``)
runs it as a checkpoint per round. :func:`search_full` runs the same search on a table of all
``2^k`` corners (the ``alias_check`` runs), to check it and for the tests.
"""

from __future__ import annotations

from typing import Callable, Mapping

import pandas as pd

from railtrack.study.confirmation import COMBINED, corner_id, corner_levels

#: state keys: round, letters, criteria, normalise_by, values {corner: {response: max}}, files {corner: path},
#: current {criterion: corner}, path {criterion: [corner, ...]}, stopped {criterion: bool}, to_run [corner],
#: done, max_rounds


def objective(criterion: str, values: Mapping[str, float], normalise_by: Mapping[str, float]) -> float:
    """The value a criterion minimises: its stress, or the largest stress / centre value."""
    if criterion == COMBINED:
        return max(float(values[r]) / float(n) for r, n in normalise_by.items())
    return float(values[criterion])


def neighbours(corner: str) -> list[str]:
    """The corners one factor flip away, in factor order."""
    flip = {"p": "m", "m": "p"}
    return [corner[:i] + flip[c] + corner[i + 1 :] for i, c in enumerate(corner)]


def start_state(
    letters,
    criteria,
    start: Mapping[str, str],
    values: Mapping[str, Mapping[str, float]],
    files: Mapping[str, str],
    normalise_by: Mapping[str, float],
    max_rounds: int = 20,
) -> dict:
    """The state before round 0: the known corners (``values``, ``files``) and each criterion's start."""
    missing = [c for c in start.values() if c not in values]
    if missing:
        raise ValueError(f"start corners without a run: {missing}")
    return {
        "round": -1,
        "letters": list(letters),
        "criteria": list(criteria),
        "normalise_by": {r: float(v) for r, v in normalise_by.items()},
        "values": {c: {r: float(v) for r, v in vals.items()} for c, vals in values.items()},
        "files": dict(files),
        "current": dict(start),
        "path": {c: [start[c]] for c in criteria},
        "stopped": {c: False for c in criteria},
        "to_run": [],
        "done": False,
        "max_rounds": int(max_rounds),
    }


def search_round(state: dict, new_values: Mapping[str, Mapping[str, float]], new_files: Mapping[str, str]) -> dict:
    """One round: take the last round's runs (``new_values``, ``new_files``), move every criterion as far as
    the known corners allow, and list the corners the next batch must run (``to_run``)."""
    s = {k: (v.copy() if isinstance(v, (dict, list)) else v) for k, v in state.items()}
    s["path"] = {c: list(p) for c, p in state["path"].items()}
    s["values"].update({c: {r: float(v) for r, v in vals.items()} for c, vals in new_values.items()})
    s["files"].update(new_files)
    asked = [c for c in state["to_run"] if c not in s["values"]]
    if asked:
        raise ValueError(f"round {state['round']} asked for runs that did not come back: {asked}")
    s["round"] = state["round"] + 1
    to_run: list[str] = []
    for crit in s["criteria"]:
        while not s["stopped"][crit]:
            cur = s["current"][crit]
            unknown = [n for n in neighbours(cur) if n not in s["values"]]
            if unknown:
                to_run += [n for n in unknown if n not in to_run]
                break
            f = {n: objective(crit, s["values"][n], s["normalise_by"]) for n in neighbours(cur)}
            best = min(f, key=lambda n: (f[n], n))
            if f[best] < objective(crit, s["values"][cur], s["normalise_by"]):
                s["current"][crit] = best
                s["path"][crit].append(best)
            else:
                s["stopped"][crit] = True
    s["to_run"] = sorted(to_run)
    s["done"] = not to_run
    if to_run and s["round"] + 1 >= s["max_rounds"]:
        raise ValueError(
            f"corner_search.max_rounds = {s['max_rounds']}: the search has not stopped after {s['max_rounds']} rounds "
            f"(criteria still moving: {[c for c in s['criteria'] if not s['stopped'][c]]}); raise it"
        )
    return s


def summary(state: dict, full: pd.DataFrame | None = None, n_prior: int = 0) -> pd.DataFrame:
    """One row per criterion: start, best corner found, its simulated objective, the moves and rounds;
    with ``full`` (responses of all 2^k corners, index = corner id) the true best beside it."""
    rows = []
    letters = state["letters"]
    for crit in state["criteria"]:
        best = state["current"][crit]
        row = {
            "criterion": crit,
            "start": state["path"][crit][0],
            "best": best,
            **corner_levels(best, letters),
            "objective": objective(crit, state["values"][best], state["normalise_by"]),
            "start_objective": objective(crit, state["values"][state["path"][crit][0]], state["normalise_by"]),
            "moves": len(state["path"][crit]) - 1,
            "path": " > ".join(state["path"][crit]),
        }
        row.update({f"simulated_{r}": v for r, v in state["values"][best].items()})
        if full is not None:
            f = full.apply(lambda v: objective(crit, v, state["normalise_by"]), axis=1)
            true = str(f.idxmin())
            row.update(
                {
                    "full_best": true,
                    "full_objective": float(f.min()),
                    "found_true_best": bool(f[best] <= f.min()),  # a tie (a factor without effect) counts
                    "rank_in_full": int((f < f[best]).sum()) + 1,
                }
            )
        rows.append(row)
    out = pd.DataFrame(rows)
    out["rounds"] = state["round"] + 1
    out["corners_known"] = len(state["values"])
    out["search_runs"] = len(state["values"]) - n_prior
    return out


def full_table(responses: pd.DataFrame, coded: pd.DataFrame, letters) -> pd.DataFrame:
    """The full factorial's responses indexed by corner id (``results/full/responses.csv`` and its design)."""
    ids = [corner_id(coded.loc[r].to_dict(), letters) for r in responses.index]
    return responses.set_axis(ids)


def search_full(
    full: pd.DataFrame,
    criteria,
    start: Mapping[str, str],
    prior,
    normalise_by: Mapping[str, float],
    letters,
    on_round: Callable[[dict], None] | None = None,
) -> dict:
    """The search run on the table of all corners (``full``, index corner id): the corners ``prior`` are
    known from the start (the design's runs, the confirmation runs); returns the final state."""
    names = list(normalise_by)
    take = lambda corners: {c: full.loc[c, names].to_dict() for c in corners}  # noqa: E731
    known = set(prior) | set(start.values())
    state = start_state(letters, criteria, start, take(known), {}, normalise_by)
    state = search_round(state, {}, {})
    while not state["done"]:
        if on_round:
            on_round(state)
        state = search_round(state, take(state["to_run"]), {})
    return state


def n_search_runs(state: dict, prior) -> int:
    """Runs the search added to the corners known before it."""
    return len(set(state["values"]) - set(prior))


__all__ = [
    "objective",
    "neighbours",
    "start_state",
    "search_round",
    "summary",
    "full_table",
    "search_full",
    "n_search_runs",
]
