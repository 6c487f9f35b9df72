"""Tests of railtrack.doe designs: alias structure checked by brute force.

The brute-force helpers below use only the ±1 design matrix (``design.coded``)
and itertools/numpy; they do not call the alias code under test.
"""

from itertools import combinations, product

import numpy as np
import pandas as pd
import pytest
from study_designs import STUDY_FACTORS, standard_design

from railtrack.doe import (
    DesignError,
    FactorialDesign,
    max_resolution,
    to_coded,
    to_physical,
)

LETTERS = list("ABCDEFGH")


# --------------------------------------------------------------------------- brute force
def factorial_matrix(design):
    X = design.coded.loc[design.factorial_runs]
    cols = list(X.columns)
    return {c: X[c].to_numpy() for c in cols}, cols


def column_product(X, letters):
    out = np.ones(len(X[letters[0]]), dtype=int)
    for c in letters:
        out = out * X[c]
    return out


def brute_words(design):
    """All words (letter subsets) whose column product is constant over the runs.

    Returns a dict word -> sign (+1/-1)."""
    X, cols = factorial_matrix(design)
    out = {}
    for r in range(1, len(cols) + 1):
        for sub in combinations(cols, r):
            prod = column_product(X, sub)
            if np.all(prod == prod[0]):
                out["".join(sub)] = int(prod[0])
    return out


def brute_alias_groups(design, max_order):
    """Group all words of order <= max_order by their column (up to sign)."""
    X, cols = factorial_matrix(design)
    groups = {}
    for r in range(1, max_order + 1):
        for sub in combinations(cols, r):
            prod = column_product(X, sub)
            key = tuple(prod * prod[0])  # sign-normalised column
            groups.setdefault(key, []).append("".join(sub))
    return list(groups.values())


def brute_wlp(words):
    wlp = {}
    for w in words:
        wlp[len(w)] = wlp.get(len(w), 0) + 1
    return wlp


# --------------------------------------------------------------------------- default design
@pytest.fixture(scope="module")
def d83():
    return FactorialDesign.from_generators(LETTERS, {"F": "ABC", "G": "ABD", "H": "BCDE"})


TEXTBOOK_83 = {"ABCF", "ABDG", "CDFG", "BCDEH", "ADEFH", "ACEGH", "BEFGH"}


@pytest.mark.verifies(
    section="doe",
    claim="the default 2^(8−3) design in Yates order, generated columns F = ABC, G = ABD, H = BCDE",
    reference="identity",
    tolerance="exact",
)
def test_default_design_runs_in_yates_order(d83):
    X = d83.coded
    assert X.index.name == "run"
    assert list(X.index) == [f"r{i:02d}" for i in range(1, 33)]
    assert list(X.columns) == LETTERS
    assert d83.n_runs == 32 and d83.base_factors == tuple("ABCDE")
    # Yates order built independently: A alternates fastest
    rows = [tuple(reversed(t)) for t in product((-1, 1), repeat=5)]
    base = np.array(rows)
    np.testing.assert_array_equal(X[list("ABCDE")].to_numpy(), base)
    A, B, C, D, E = base.T
    np.testing.assert_array_equal(X["F"], A * B * C)
    np.testing.assert_array_equal(X["G"], A * B * D)
    np.testing.assert_array_equal(X["H"], B * C * D * E)
    assert len(set(map(tuple, X.to_numpy()))) == 32


@pytest.mark.verifies(
    section="doe",
    claim="defining relation of the default design",
    reference="second implementation (brute force over the columns); publication (Montgomery)",
    tolerance="exact",
)
def test_default_defining_relation_matches_brute_force_and_textbook(d83):
    brute = brute_words(d83)
    assert set(brute) == TEXTBOOK_83
    assert all(s == 1 for s in brute.values())
    assert set(d83.defining_relation()) == TEXTBOOK_83
    assert len(d83.defining_relation()) == 2**3 - 1


@pytest.mark.verifies(
    section="doe", claim="word-length pattern {4: 3, 5: 4}, resolution IV", reference="brute force", tolerance="exact"
)
def test_default_word_length_pattern_and_resolution(d83):
    wlp = d83.word_length_pattern()
    assert brute_wlp(brute_words(d83)) == {4: 3, 5: 4}
    assert {L: n for L, n in wlp.items() if n} == {4: 3, 5: 4}
    assert wlp[3] == 0 and set(wlp) == set(range(3, 9))
    assert d83.resolution == 4 and d83.resolution_roman == "IV"
    assert d83.name == "2^(8-3)_IV"


@pytest.mark.verifies(section="doe", claim="main-effect aliases", reference="brute force", tolerance="exact")
def test_default_main_effect_aliases_match_brute_force(d83):
    groups = brute_alias_groups(d83, 3)
    expected = {}
    for g in groups:
        for m in [w for w in g if len(w) == 1]:
            expected[m] = sorted(w for w in g if w != m)
    got = {k: sorted(v) for k, v in d83.aliases(max_order=3).items()}
    assert got == expected
    # textbook: A = BCF = BDG, E and H have no aliases below 4fi
    assert got["A"] == ["BCF", "BDG"]
    assert got["C"] == ["ABF", "DFG"]
    assert got["E"] == [] and got["H"] == []
    # no main effect is aliased with a main effect or a 2fi (resolution IV)
    assert all(len(w) == 3 for v in got.values() for w in v)


@pytest.mark.verifies(
    section="doe",
    claim="two-factor interaction chains (AB = CF = DG, CD = FG, …) and clear 2fis",
    reference="brute force",
    tolerance="exact",
)
def test_default_two_factor_chains_match_brute_force(d83):
    groups = brute_alias_groups(d83, 2)
    brute_chains = {frozenset(g) for g in groups if all(len(w) == 2 for w in g)}
    got = d83.two_factor_chains()
    assert {frozenset(c) for c in got} == brute_chains
    # all 28 2fis covered exactly once
    flat = [w for c in got for w in c]
    assert sorted(flat) == sorted("".join(p) for p in combinations(LETTERS, 2))
    aliased = {frozenset(c) for c in d83.aliased_two_factor_chains()}
    assert aliased == {
        frozenset(s.split("=")) for s in ["AB=CF=DG", "AC=BF", "AD=BG", "AF=BC", "AG=BD", "CD=FG", "CG=DF"]
    }
    assert ["AB", "CF", "DG"] in got and ["CD", "FG"] in got
    clear = d83.clear_two_factor_interactions()
    brute_clear = sorted(g[0] for g in groups if len(g) == 1 and len(g[0]) == 2)
    assert sorted(clear) == brute_clear
    # every 2fi with E or H is clear (no length-4 word contains E or H)
    assert sorted(clear) == sorted(w for w in flat if "E" in w or "H" in w)
    assert len(clear) == 13


@pytest.mark.verifies(
    section="doe", claim="alias classes partition the 31 contrasts", reference="identity", tolerance="exact"
)
def test_alias_classes_partition_the_contrasts(d83):
    classes = d83.alias_classes()
    assert len(classes) == 31
    kinds = [c.kind for c in classes]
    assert kinds.count("main") == 8 and kinds.count("2fi chain") == 20
    assert kinds.count("higher-order") == 3
    assert d83.chain_of("DG") == "AB=CF=DG"


def test_centre_points_and_ids():
    d = standard_design("2^(8-3)_IV", center_points=2)
    X = d.coded
    assert list(X.index[-2:]) == ["c1", "c2"]
    assert (X.loc[["c1", "c2"]] == 0).all().all()
    assert d.n_runs == 32 and d.center_points == 2 and len(X) == 34


# --------------------------------------------------------------------------- other designs
@pytest.mark.verifies(
    section="doe",
    claim="resolution V 2^(8−2): words, pattern, every 2fi clear",
    reference="brute force",
    tolerance="exact",
)
def test_resolution_v_2_8_2():
    d = standard_design("2^(8-2)_V")
    brute = brute_words(d)
    assert set(brute) == {"ABCDG", "ABEFH", "CDEFGH"}
    assert set(d.defining_relation()) == set(brute)
    assert {L: n for L, n in d.word_length_pattern().items() if n} == {5: 2, 6: 1}
    assert d.resolution == 5 and d.n_runs == 64
    assert d.aliased_two_factor_chains() == []
    assert len(d.clear_two_factor_interactions()) == 28
    # requesting V is fine
    FactorialDesign.from_generators(LETTERS, ["G=ABCD", "H=ABEF"], resolution=5)


@pytest.mark.verifies(
    section="doe", claim="full 2^8 has no words, 256 distinct runs", reference="identity", tolerance="exact"
)
def test_full_2_8_has_no_words():
    d = standard_design("2^8")
    assert d.n_runs == 256 and d.defining_relation() == []
    assert all(n == 0 for n in d.word_length_pattern().values())
    assert d.resolution is None and d.resolution_roman == "full"
    assert len(set(map(tuple, d.matrix))) == 256
    assert FactorialDesign.full(LETTERS) == d
    assert len(d.clear_two_factor_interactions()) == 28


def test_signed_generators():
    for gens in (["F=-ABC"], ["-F=ABC"], {"F": "-ABC"}):
        d = FactorialDesign.from_generators("ABCDF", gens)
        assert brute_words(d) == {"ABCF": -1}
        assert d.defining_relation() == ["-ABCF"]
        X = d.coded
        np.testing.assert_array_equal(X["F"], -X["A"] * X["B"] * X["C"])
    d = FactorialDesign.from_generators("ABCDF", ["-F=-ABC"])
    assert d.defining_relation() == ["ABCF"]


def test_string_generators_equal_dict_generators(d83):
    d = FactorialDesign.from_generators(LETTERS, ["F=ABC", "G=ABD", "H=BCDE"])
    assert d == d83 and d.generators == {"F": "ABC", "G": "ABD", "H": "BCDE"}


# --------------------------------------------------------------------------- fold-over
@pytest.mark.verifies(section="doe", claim="full fold-over of the default", reference="brute force", tolerance="exact")
def test_full_fold_over_of_default(d83):
    f = d83.fold_over()
    X, X0 = f.coded, d83.coded
    assert f.n_runs == 64 and len(set(map(tuple, f.matrix))) == 64
    np.testing.assert_array_equal(X.iloc[:32].to_numpy(), X0.to_numpy())
    np.testing.assert_array_equal(X.iloc[32:].to_numpy(), -X0.to_numpy())
    assert list(f.blocks.iloc[[0, 31, 32, 63]]) == [1, 1, 2, 2]
    # combined defining relation: the even-length words only
    brute = brute_words(f)
    assert set(brute) == {"ABCF", "ABDG", "CDFG"}
    assert set(f.defining_relation()) == set(brute)
    assert f.resolution == 4
    # the 2fi chains of a resolution IV design are NOT broken by a full fold-over
    assert {frozenset(c) for c in f.aliased_two_factor_chains()} == {
        frozenset(c) for c in d83.aliased_two_factor_chains()
    }
    # but the 5-letter words are gone: E and H main effects/3fis de-aliased
    assert {frozenset(g) for g in brute_alias_groups(f, 2) if len(g) > 1} == {
        frozenset(c) for c in f.aliased_two_factor_chains()
    }


@pytest.mark.verifies(
    section="doe", claim="single-factor fold-over clears that factor's 2fis", reference="brute force", tolerance="exact"
)
def test_single_factor_fold_over_clears_its_2fis(d83):
    f = d83.fold_over("A")
    assert f.n_runs == 64
    brute = brute_words(f)
    assert set(brute) == {"CDFG", "BCDEH", "BEFGH"}
    assert set(f.defining_relation()) == set(brute)
    clear = set(f.clear_two_factor_interactions())
    assert {w for w in clear if "A" in w} == {"A" + x for x in "BCDEFGH"}
    groups = brute_alias_groups(f, 2)
    assert {frozenset(g) for g in groups if len(g) > 1 and all(len(w) == 2 for w in g)} == {
        frozenset(c) for c in f.aliased_two_factor_chains()
    }
    assert {frozenset(c) for c in f.aliased_two_factor_chains()} == {
        frozenset(("CD", "FG")),
        frozenset(("CF", "DG")),
        frozenset(("CG", "DF")),
    }


@pytest.mark.verifies(
    section="doe",
    claim="fold-over of a resolution III design gives resolution IV",
    reference="brute force; publication",
    tolerance="exact",
)
def test_fold_over_of_resolution_iii_gives_iv():
    d = FactorialDesign.from_generators("ABCDEFG", ["D=AB", "E=AC", "F=BC", "G=ABC"])
    assert d.resolution == 3
    f = d.fold_over()
    assert f.n_runs == 16 and f.resolution == 4
    assert set(f.defining_relation()) == set(brute_words(f))
    assert all(len(w) == 4 for w in f.defining_relation())


def test_full_factorial_cannot_be_folded():
    with pytest.raises(DesignError):
        FactorialDesign.full("ABC").fold_over()


# --------------------------------------------------------------------------- errors
@pytest.mark.verifies(
    section="doe",
    claim="impossible designs are errors (no resolution V in 32 runs)",
    reference="publication (table of 2^(k−p) designs)",
    tolerance="message",
)
def test_impossible_resolution_v_in_32_runs():
    with pytest.raises(DesignError) as exc:
        FactorialDesign.from_generators(LETTERS, {"F": "ABC", "G": "ABD", "H": "BCDE"}, resolution=5)
    msg = str(exc.value)
    assert "requested resolution V" in msg and "resolution IV" in msg
    assert "32-run 2^(8-3)" in msg and "does not exist" in msg
    assert "64 runs" in msg


def test_resolution_achievable_with_other_generators():
    # F=AB, ... gives III but IV exists in 32 runs for 8 factors
    with pytest.raises(DesignError, match="resolution IV exists"):
        FactorialDesign.from_generators(LETTERS, ["F=AB", "G=ACD", "H=BCDE"], resolution=4)


@pytest.mark.parametrize(
    "gens, pattern",
    [
        (["F=ABB", "G=ABD", "H=BCDE"], r"'F=ABB' repeats letter"),
        (["F=A", "G=ABD", "H=BCDE"], r"'F=A' would alias main effect F with main effect A"),
        (["F=ABC", "F=ABD", "H=BCDE"], r"'F=ABD' repeats factor F"),
        (["F=ABC", "G=ABC", "H=BCDE"], r"inconsistent generators 'F=ABC', 'G=ABC'.*FG"),
        (["F=ABZ"], r"'F=ABZ' uses unknown letter\(s\) Z"),
        (["f=abc"], r"upper-case"),
        (["F=AB1"], r"contains '1'"),
        ([""], r"empty generator"),
        (["F="], r"incomplete"),
        (["FABC"], r"must have the form 'F=ABC'"),
        (["F==ABC"], r"must have the form"),
        (["G=ABF", "F=ABC"], r"'G=ABF' uses generated factor\(s\) F"),
        ({"A": "BC", "F": "ABC"}, r"uses generated factor\(s\) A.*base factors"),
        (["F=ABCF"], r"in terms of itself"),
        (["FG=ABC"], r"one generated factor letter"),
        (42, r"generators must be"),
    ],
)
def test_bad_generators(gens, pattern):
    with pytest.raises(DesignError, match=pattern):
        FactorialDesign.from_generators(LETTERS, gens)


def test_too_many_factors_for_run_size():
    # 8 factors in 8 runs: only 4 words of length >= 2 exist on 3 base factors
    with pytest.raises(DesignError, match="inconsistent generators"):
        FactorialDesign.from_generators(LETTERS, ["D=AB", "E=AC", "F=BC", "G=ABC", "H=AB"])


def test_bad_factors_and_names():
    with pytest.raises(DesignError, match="repeated"):
        FactorialDesign.full(["A", "B", "A"])
    with pytest.raises(DesignError, match="reserved"):
        FactorialDesign.full("ABI")
    with pytest.raises(DesignError, match="single upper-case"):
        FactorialDesign.full(["A", "b"])
    with pytest.raises(DesignError, match="non-negative"):
        FactorialDesign.full("AB", center_points=-1)


@pytest.mark.verifies(
    section="doe", claim="maximum resolution table", reference="publication (Montgomery)", tolerance="exact"
)
def test_max_resolution_table():
    # Box-Hunter / Montgomery table of the highest resolution
    assert max_resolution(8, 3) == (4, True)
    assert max_resolution(8, 2) == (5, True)
    assert max_resolution(5, 1) == (5, True)
    assert max_resolution(6, 2) == (4, True)
    assert max_resolution(9, 5) == (3, True)
    assert max_resolution(7, 4) == (3, True)
    assert max_resolution(8, 0) == (None, True)


# --------------------------------------------------------------------------- coding
@pytest.mark.verifies(section="doe", claim="coded ↔ physical levels round trip", reference="identity", tolerance="1e-7")
def test_coded_physical_round_trip(d83):
    levels = {f: (1.0 + i, 3.0 + 2 * i) for i, f in enumerate(LETTERS)}
    d = standard_design(center_points=1)
    phys = to_physical(d.coded, levels)
    assert phys.loc["r01", "B"] == 2.0 and phys.loc["r02", "A"] == 3.0
    assert phys.loc["c1", "C"] == pytest.approx((3.0 + 7.0) / 2)
    back = to_coded(phys, levels)
    np.testing.assert_allclose(back.to_numpy(), d.coded.to_numpy())
    assert to_coded({"A": 2.0}, levels) == {"A": 0.0}
    s = to_physical(pd.Series({"A": 1.0, "B": -1.0}), levels)
    assert list(s) == [3.0, 2.0]
    table = d.side_by_side(levels, names=STUDY_FACTORS)
    assert list(table.columns) == LETTERS + list(STUDY_FACTORS.values())
    assert table.loc["r02", "A_sleeper"] == 3.0 and table.loc["r02", "A"] == 1
    with pytest.raises(DesignError, match="equal"):
        to_physical(d.coded, {"A": (1.0, 1.0)})
