"""The local corner search: finds the best corner of a response with few runs, and says when it cannot go on."""

from itertools import product

import numpy as np
import pandas as pd
import pytest

from railtrack.study.confirmation import COMBINED, corner_id
from railtrack.study.corner_search import neighbours, search_full, search_round, start_state, summary

LETTERS = list("ABCDEF")
NAMES = ["sigma_rail_seat", "sigma_rail"]


def _full():
    """All 2^6 corners of two responses: linear terms with interactions (sigma_rail's best corner is not
    the linear terms' best corner, an AB interaction reverses A)."""
    rows = {}
    for x in product((-1.0, 1.0), repeat=len(LETTERS)):
        a, b, c, d, e, f = x
        rows[corner_id(dict(zip(LETTERS, x)), LETTERS)] = {
            "sigma_rail_seat": 10 - 2 * a + 1.5 * b - 0.5 * c + 0.3 * d + 0.2 * a * b,
            "sigma_rail": 50 + 1 * a - 3 * c + 0.5 * e - 2.0 * a * b + 0.1 * f,
        }
    return pd.DataFrame.from_dict(rows, orient="index")


def test_the_search_finds_every_criterion_s_best_corner_with_fewer_runs_than_the_full_factorial():
    full = _full()
    norm = {"sigma_rail_seat": 10.0, "sigma_rail": 50.0}
    start = {"sigma_rail_seat": "mmmmmm", "sigma_rail": "mmmmmm", COMBINED: "pmpmpm"}  # deliberately poor starts
    state = search_full(full, list(start), start, [], norm, LETTERS)
    table = summary(state, full).set_index("criterion")
    assert table["found_true_best"].all(), table[["best", "full_best"]]
    assert table.loc["sigma_rail_seat", "best"] == "pmpmmm"  # -2a + 1.5b - 0.5c + 0.3d + 0.2ab; E, F tie: m first
    assert table.loc["sigma_rail", "objective"] == pytest.approx(full["sigma_rail"].min())
    # the moves are one flip each, and the runs far fewer than 2^6
    for path in table["path"]:
        steps = path.split(" > ")
        assert all(sum(a != b for a, b in zip(p, q)) == 1 for p, q in zip(steps, steps[1:]))
    assert table["search_runs"].iloc[0] == len(state["values"]) < 2 ** len(LETTERS) / 2


def test_known_corners_cost_nothing_and_a_missing_run_is_an_error():
    full = _full()
    norm = {"sigma_rail_seat": 10.0, "sigma_rail": 50.0}
    start = {"sigma_rail_seat": "mmmmmm"}
    prior = neighbours("mmmmmm")
    values = {c: full.loc[c].to_dict() for c in prior + ["mmmmmm"]}
    state = search_round(start_state(LETTERS, list(start), start, values, {}, norm), {}, {})
    # every neighbour of the start was known: the search moved at once, and asks only for unknown corners
    assert len(state["path"]["sigma_rail_seat"]) > 1
    assert not set(state["to_run"]) & set(values)
    with pytest.raises(ValueError, match="did not come back"):
        search_round(state, {}, {})
    with pytest.raises(ValueError, match="start corners without a run"):
        start_state(LETTERS, ["sigma_rail"], {"sigma_rail": "pppppp"}, {}, {}, norm)


def test_max_rounds_stops_the_search_with_the_key_named():
    full = _full()
    norm = {"sigma_rail_seat": 10.0, "sigma_rail": 50.0}
    start = {"sigma_rail_seat": "mmmmmm"}
    state = start_state(LETTERS, ["sigma_rail_seat"], start, {"mmmmmm": full.loc["mmmmmm"].to_dict()}, {}, norm, 1)
    with pytest.raises(ValueError, match="corner_search.max_rounds = 1"):
        search_round(state, {}, {})
    assert np.isfinite(full.to_numpy()).all()
