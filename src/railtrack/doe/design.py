"""Regular two-level full and fractional factorial designs.

:class:`FactorialDesign` holds the ±1 design matrix of the factorial runs (in
standard Yates order for designs built from generators), the centre points,
the generators and the defining relation, and answers alias questions.

The package is generic: the study's factors and its design are in the study config
(``config/config.yaml``: ``factors``, ``design``).
"""

from __future__ import annotations

from functools import cached_property
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .aliasing import AliasClass, alias_classes
from .coding import to_physical
from .errors import DesignError
from .generators import (
    Generator,
    check_factors,
    defining_group,
    generators_from_group,
    max_resolution,
    parse_generators,
    roman,
)
from .words import mask_of, signed_word_str, word_length, word_sort_key

__all__ = ["FactorialDesign"]


class FactorialDesign:
    """A regular two-level (fractional) factorial design with centre points.

    Build it with :meth:`from_generators` or :meth:`full`; derive follow-ups
    with :meth:`fold_over`.

    Attributes
    ----------
    factors : tuple of str
        Factor letters in order.
    base_factors : tuple of str
        Factors varied as a full factorial (not generated).
    generators : dict of str to str
        Generated letter -> signed base word, e.g. ``{"F": "ABC"}``.
    n_runs : int
        Number of factorial runs ``2^(k-p)``.
    center_points : int
        Number of centre runs (all factors at coded 0).
    resolution : int or None
        Length of the shortest defining word; ``None`` for a full factorial
        (no defining words; see :attr:`resolution_roman`).
    """

    def __init__(
        self,
        factors: Sequence[str],
        generators: Sequence[Generator],
        matrix: np.ndarray,
        center_points: int = 0,
        description: str | None = None,
        blocks: Sequence[int] | None = None,
    ):
        # Low-level constructor; prefer from_generators / full / fold_over.
        self.factors: tuple[str, ...] = check_factors(factors)
        self._gens: tuple[Generator, ...] = tuple(generators)
        gen_letters = {g.letter for g in self._gens}
        self.base_factors: tuple[str, ...] = tuple(f for f in self.factors if f not in gen_letters)
        m = np.asarray(matrix, dtype=np.int8)
        if m.ndim != 2 or m.shape[1] != len(self.factors):
            raise DesignError(f"design matrix must have {len(self.factors)} columns")
        if not np.all(np.abs(m) == 1):
            raise DesignError("factorial runs must be coded -1/+1")
        m.setflags(write=False)
        self._matrix = m
        if int(center_points) != center_points or center_points < 0:
            raise DesignError(f"center_points must be a non-negative integer, got {center_points!r}")
        self.center_points: int = int(center_points)
        self.n_runs: int = m.shape[0]
        self._words = tuple(sorted(defining_group(self.factors, self._gens), key=lambda sm: word_sort_key(sm[1])))
        self.description = description or self._default_description()
        self._blocks = None if blocks is None else tuple(int(b) for b in blocks)
        # every defining word must be constant (= its sign) over the runs
        for sign, mask in self._words:
            col = self._column(mask)
            if not np.all(col == sign):
                raise DesignError(f"design matrix does not satisfy I = {signed_word_str(sign, mask, self.factors)}")

    # ------------------------------------------------------------ builders
    @classmethod
    def from_generators(
        cls,
        factors: Sequence[str] | str,
        generators: Mapping[str, str] | Sequence[str] | str | None = None,
        center_points: int = 0,
        resolution: int | None = None,
    ) -> "FactorialDesign":
        """Design from generators, runs in standard (Yates) order.

        Parameters
        ----------
        factors : list of str or str
            Factor letters in order, e.g. ``list("ABCDEFGH")``.
        generators : dict, list of str, str or None
            ``{"F": "ABC", "G": "ABD", "H": "BCDE"}`` or ``["F=ABC", ...]``; a
            sign is allowed (``"F=-ABC"`` or ``"-F=ABC"``).  ``None`` or empty
            gives the full factorial.
        center_points : int, optional
            Number of centre runs appended after the factorial runs.
        resolution : int, optional
            Required minimum resolution; a :class:`DesignError` is raised if
            the generators give less (the message also says what the run size
            can give at best).

        Returns
        -------
        FactorialDesign

        Raises
        ------
        DesignError
            Bad generator strings, inconsistent generators, or a resolution the
            design does not reach.

        Notes
        -----
        Yates order: run ``i`` (0-based) has base factor ``j`` at ``+1`` if
        bit ``j`` of ``i`` is set, so the first base factor alternates fastest
        and run r01 has all base factors low.  Generated columns are the signed
        products of base columns.
        """
        factors = check_factors(factors)
        gens = parse_generators(factors, generators)
        gen_letters = {g.letter for g in gens}
        base = [f for f in factors if f not in gen_letters]
        n = len(base)
        N = 2**n
        idx = np.arange(N)
        cols = {}
        for j, f in enumerate(base):
            cols[f] = np.where((idx >> j) & 1, 1, -1)
        for g in gens:
            col = np.full(N, g.sign)
            for ch in g.word:
                col = col * cols[ch]
            cols[g.letter] = col
        matrix = np.column_stack([cols[f] for f in factors])
        design = cls(factors, gens, matrix, center_points)
        if resolution is not None:
            design._require_resolution(resolution)
        return design

    @classmethod
    def full(cls, factors: Sequence[str] | str, center_points: int = 0) -> "FactorialDesign":
        """Full two-level factorial ``2^k`` in Yates order.

        Parameters
        ----------
        factors : list of str or str
            Factor letters.
        center_points : int, optional
            Number of centre runs.

        Returns
        -------
        FactorialDesign
        """
        return cls.from_generators(factors, None, center_points)

    def _require_resolution(self, requested: int) -> None:
        if isinstance(requested, bool) or int(requested) != requested or requested < 1:
            raise DesignError(f"resolution must be a positive integer, got {requested!r}")
        requested = int(requested)
        got = self.resolution
        if got is None or got >= requested:
            return
        k, p = len(self.factors), len(self._gens)
        best, exact = max_resolution(k, p)
        shortest = [w for w in self.defining_relation() if len(w.lstrip("-")) == got]
        msg = (
            f"requested resolution {roman(requested)} ({requested}), but generators "
            f"{self._gen_text()} give resolution {roman(got)} ({got}); shortest "
            f"defining words: {', '.join(shortest)}."
        )
        if best is not None and best < requested:
            qual = "is" if exact else "is at most"
            msg += (
                f" A {self.n_runs}-run 2^({k}-{p}) design of resolution "
                f"{roman(requested)} does not exist: the maximum for {k} factors in "
                f"{self.n_runs} runs {qual} {roman(best)}."
            )
            for q in range(p - 1, -1, -1):
                r, ex = max_resolution(k, q)
                if r is None or r >= requested:
                    msg += f" Resolution {roman(requested)} needs at least {2 ** (k - q)} runs (a 2^({k}-{q}) design)."
                    break
        else:
            msg += f" A 2^({k}-{p}) design of resolution {roman(best)} exists; choose other generators."
        raise DesignError(msg)

    # ------------------------------------------------------------ basic facts
    @property
    def generators(self) -> dict[str, str]:
        """Generated letter -> signed base word (``{"F": "ABC", "H": "-BCDE"}``)."""
        return {g.letter: g.value() for g in self._gens}

    @property
    def generator_strings(self) -> list[str]:
        """Generators as ``["F=ABC", ...]``."""
        return [g.text() for g in self._gens]

    def _gen_text(self) -> str:
        return ", ".join(self.generator_strings) or "(none)"

    def _default_description(self) -> str:
        k, p = len(self.factors), len(self._gens)
        return f"2^{k}" if p == 0 else f"2^({k}-{p})"

    @property
    def name(self) -> str:
        """``"2^(8-3)_IV"``-style name (``"2^8"`` for a full factorial)."""
        k, p = len(self.factors), len(self._gens)
        if p == 0:
            return f"2^{k}"
        return f"2^({k}-{p})_{roman(self.resolution)}"

    @property
    def n_factors(self) -> int:
        """Number of factors ``k``."""
        return len(self.factors)

    @property
    def n_generators(self) -> int:
        """Number of generators ``p``."""
        return len(self._gens)

    @property
    def matrix(self) -> np.ndarray:
        """Read-only ``n_runs x k`` ±1 matrix of the factorial runs."""
        return self._matrix

    @property
    def factorial_runs(self) -> list[str]:
        """Run ids of the factorial runs, ``"r01"``..."""
        width = max(2, len(str(self.n_runs)))
        return [f"r{i + 1:0{width}d}" for i in range(self.n_runs)]

    @property
    def centre_runs(self) -> list[str]:
        """Run ids of the centre runs, ``"c1"``, ``"c2"``, ..."""
        return [f"c{i + 1}" for i in range(self.center_points)]

    @property
    def run_ids(self) -> list[str]:
        """All run ids, factorial first."""
        return self.factorial_runs + self.centre_runs

    @property
    def coded(self) -> pd.DataFrame:
        """Coded design: factorial runs (±1) then centre runs (0).

        Returns
        -------
        pandas.DataFrame
            Index ``run`` (``"r01"``.., ``"c1"``..), one int column per factor.
        """
        values = np.vstack(
            [self._matrix.astype(np.int64), np.zeros((self.center_points, self.n_factors), dtype=np.int64)]
        )
        df = pd.DataFrame(values, columns=list(self.factors), index=pd.Index(self.run_ids, name="run"))
        return df

    @property
    def blocks(self) -> pd.Series:
        """Block of each run: 1 for the runs of the original design, 2 for the
        runs added by a fold-over (all 1 unless built by :meth:`fold_over`);
        centre runs belong to block 1."""
        b = self._blocks or (1,) * self.n_runs
        return pd.Series(list(b) + [1] * self.center_points, index=pd.Index(self.run_ids, name="run"), name="block")

    def physical(self, levels: Mapping[str, tuple[float, float]]) -> pd.DataFrame:
        """Physical values of every run (see :func:`railtrack.doe.to_physical`)."""
        return to_physical(self.coded, levels)

    def side_by_side(
        self, levels: Mapping[str, tuple[float, float]], names: Mapping[str, str] | None = None
    ) -> pd.DataFrame:
        """Coded and physical values side by side.

        Parameters
        ----------
        levels : dict of str to (float, float)
            Factor letter -> (low, high) physical level.
        names : dict of str to str, optional
            Factor letter -> column name for the physical value (e.g. the
            factors' ``name`` of a study config); default ``"<letter>_physical"``.

        Returns
        -------
        pandas.DataFrame
            Coded columns ``A..`` then one physical column per factor in
            ``levels``.
        """
        coded = self.coded
        phys = to_physical(coded, levels)
        names = dict(names or {})
        out = coded.copy()
        for f in self.factors:
            if f in levels:
                out[names.get(f, f"{f}_physical")] = phys[f]
        return out

    def _column(self, mask: int) -> np.ndarray:
        col = np.ones(self.n_runs, dtype=np.int64)
        for i in range(self.n_factors):
            if mask >> i & 1:
                col = col * self._matrix[:, i]
        return col

    def column(self, word: str) -> np.ndarray:
        """±1 column of an effect word over the factorial runs (``"AB"`` → A·B).

        Parameters
        ----------
        word : str
            Factor letters, optionally with a leading ``-``.

        Returns
        -------
        numpy.ndarray
        """
        sign = -1 if word.startswith("-") else 1
        try:
            mask = mask_of(word.lstrip("+-"), self.factors)
        except ValueError as exc:
            raise DesignError(str(exc)) from None
        return sign * self._column(mask)

    # ------------------------------------------------------------ aliasing
    def defining_relation(self) -> list[str]:
        """All ``2^p - 1`` words of the defining relation ``I = w1 = w2 = ...``.

        Returns
        -------
        list of str
            Words with letters in factor order, a leading ``"-"`` for a negative
            word, sorted by length then letters.  Empty for a full factorial.
        """
        return [signed_word_str(s, m, self.factors) for s, m in self._words]

    def word_length_pattern(self) -> dict[int, int]:
        """Number of defining words of each length.

        Returns
        -------
        dict of int to int
            ``{3: A3, 4: A4, ..., k: Ak}`` (all lengths 3..k, zeros included).
        """
        wlp = {L: 0 for L in range(3, self.n_factors + 1)}
        for _, m in self._words:
            wlp[word_length(m)] = wlp.get(word_length(m), 0) + 1
        return wlp

    @property
    def resolution(self) -> int | None:
        """Length of the shortest defining word (``None`` for a full factorial)."""
        if not self._words:
            return None
        return min(word_length(m) for _, m in self._words)

    @property
    def resolution_roman(self) -> str:
        """Resolution as a Roman numeral (``"IV"``), ``"full"`` if no words."""
        return roman(self.resolution)

    @cached_property
    def _classes(self) -> list[AliasClass]:
        return alias_classes(self.factors, self._words)

    def alias_classes(self) -> list[AliasClass]:
        """All ``n_runs - 1`` alias classes (estimable contrasts).

        Returns
        -------
        list of AliasClass
            Main effects first, then 2fi classes, then higher-order classes.
        """
        return list(self._classes)

    def aliases(self, max_order: int = 3) -> dict[str, list[str]]:
        """Aliases of each main effect up to interactions of ``max_order``.

        Parameters
        ----------
        max_order : int, optional
            Highest interaction order listed (default 3).

        Returns
        -------
        dict of str to list of str
            Factor letter -> aliased words (signed relative to the main effect),
            sorted by order then letters; e.g. ``{"A": ["BCF", "BDG"], ...}``.
        """
        out = {}
        for f in self.factors:
            m = mask_of(f, self.factors)
            al = [(s, m ^ w) for s, w in self._words if word_length(m ^ w) <= max_order]
            al.sort(key=lambda sm: word_sort_key(sm[1]))
            out[f] = [signed_word_str(s, w, self.factors) for s, w in al]
        return out

    def two_factor_chains(self) -> list[list[str]]:
        """Alias chains of the two-factor interactions.

        Returns
        -------
        list of list of str
            Each chain lists the 2fis of one alias class (``["AB", "CF", "DG"]``;
            canonical label ``"AB=CF=DG"``), signed relative to the first.  A clear
            2fi is a chain of length one.  Together the chains cover all
            ``k(k-1)/2`` 2fis.  (In a resolution III design a chain may also be
            aliased with a main effect; see :meth:`aliases`.)
        """
        return [c.two_factor_words for c in self._classes if c.two_factor_words]

    def aliased_two_factor_chains(self) -> list[list[str]]:
        """Only the chains with two or more 2fis."""
        return [c for c in self.two_factor_chains() if len(c) > 1]

    def clear_two_factor_interactions(self) -> list[str]:
        """2fis aliased with no main effect and no other 2fi.

        Returns
        -------
        list of str
        """
        out = []
        for c in self._classes:
            tw = c.two_factor_words
            if len(tw) == 1 and c.kind == "2fi chain":
                out.append(tw[0].lstrip("-"))
        return out

    def chain_of(self, word: str) -> str:
        """Canonical chain label (``"AB=CF=DG"``) of the class holding a 2fi.

        Parameters
        ----------
        word : str
            A two-factor interaction, e.g. ``"CF"``.

        Returns
        -------
        str
        """
        try:
            mask = mask_of(word.lstrip("+-"), self.factors)
        except ValueError as exc:
            raise DesignError(str(exc)) from None
        for c in self._classes:
            if any(m == mask for _, m in c.members):
                return c.term
        raise DesignError(f"{word!r} is aliased with the mean (a defining word)")

    # ------------------------------------------------------------ follow-ups
    def fold_over(self, factor: str | None = None) -> "FactorialDesign":
        """Fold-over: the design plus a mirror-image fraction.

        Parameters
        ----------
        factor : str, optional
            ``None`` (default): full fold-over, all signs reversed in the added
            runs.  A letter (or several letters, e.g. ``"AB"``): only those
            columns reversed.

        Returns
        -------
        FactorialDesign
            ``2 * n_runs`` factorial runs: the original runs first (same order,
            ``blocks`` = 1) then the added runs (``blocks`` = 2), centre points
            kept.  Its defining relation is the set of original words that
            contain an even number of the reversed factors; its ``generators``
            are an equivalent set derived from that relation.

        Notes
        -----
        A full fold-over of a resolution III design gives resolution IV.  A
        full fold-over of a resolution IV design keeps its even (length-4)
        words, so its 2fi chains stay aliased; a single-factor fold-over on X
        clears X and all 2fis with X.
        """
        if factor is None:
            flip_mask = (1 << self.n_factors) - 1
            what = "all factors"
        else:
            if not isinstance(factor, str) or factor.strip("+-") == "":
                raise DesignError(f"fold_over factor must be factor letter(s), got {factor!r}")
            try:
                flip_mask = mask_of(factor, self.factors)
            except ValueError as exc:
                raise DesignError(f"fold_over({factor!r}): {exc}") from None
            what = f"factor {factor}" if len(factor) == 1 else f"factors {factor}"
        if self.n_runs * 2 > 2**self.n_factors:
            raise DesignError("a full factorial cannot be folded over (it would repeat runs)")
        kept = [(s, m) for s, m in self._words if word_length(m & flip_mask) % 2 == 0]
        gens = generators_from_group(self.factors, kept)
        flip = np.array([-1 if flip_mask >> i & 1 else 1 for i in range(self.n_factors)])
        matrix = np.vstack([self._matrix, self._matrix * flip])
        desc = f"fold-over ({what}) of {self.description} [{self._gen_text()}]"
        blocks = [1] * self.n_runs + [2] * self.n_runs
        return FactorialDesign(self.factors, gens, matrix, self.center_points, desc, blocks)

    # ------------------------------------------------------------ display
    def summary(self) -> str:
        """Multi-line text: generators, defining relation, WLP, aliases, chains."""
        lines = [
            f"{self.name}: {self.n_runs} factorial runs + {self.center_points} centre run(s); {self.description}",
            f"factors: {', '.join(self.factors)} (base: {', '.join(self.base_factors)})",
            f"generators: {self._gen_text()}",
            "defining relation: I" + "".join(f" = {w}" for w in self.defining_relation()),
            "word-length pattern: " + ", ".join(f"A{L}={n}" for L, n in self.word_length_pattern().items()),
            f"resolution: {self.resolution_roman}",
            "main-effect aliases (to 3fi):",
        ]
        for f, al in self.aliases(3).items():
            lines.append(f"  {'='.join([f] + al)}")
        lines.append("2fi chains: " + "; ".join("=".join(c) for c in self.aliased_two_factor_chains()))
        lines.append("clear 2fis: " + ", ".join(self.clear_two_factor_interactions()))
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"FactorialDesign({self.name}, factors={''.join(self.factors)}, "
            f"generators={self.generator_strings}, n_runs={self.n_runs}, "
            f"center_points={self.center_points})"
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FactorialDesign):
            return NotImplemented
        return (
            self.factors == other.factors
            and self.center_points == other.center_points
            and np.array_equal(self._matrix, other._matrix)
        )

    def __hash__(self) -> int:
        return hash((self.factors, self.center_points, self._matrix.tobytes()))
