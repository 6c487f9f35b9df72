"""Parsing and checking design generators; the defining-relation group.

A generator ``F = ABC`` says that the column of factor ``F`` is the product of
the columns of the base factors ``A``, ``B`` and ``C``; equivalently the word
``ABCF`` is in the defining relation, ``I = ABCF``.  A sign is allowed:
``F = -ABC`` (or ``-F = ABC``) means ``I = -ABCF``.

Also here: the largest resolution a regular 2^(k-p) design can have
(:func:`max_resolution`), used to tell the user that e.g. a 32-run 2^(8-3)
design of resolution V does not exist.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

from .errors import DesignError
from .words import letters_of, mask_of, word_length, word_str

__all__ = [
    "Generator",
    "parse_generators",
    "check_factors",
    "defining_group",
    "generators_from_group",
    "max_resolution",
    "roman",
]

_LETTER = re.compile(r"^[A-Z]$")


def roman(r: int | None) -> str:
    """Roman numeral of a resolution (``None`` → ``"full"``).

    Parameters
    ----------
    r : int or None
        Resolution.

    Returns
    -------
    str
    """
    if r is None:
        return "full"
    numerals = [(10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I")]
    out, rest = "", int(r)
    for value, sym in numerals:
        while rest >= value:
            out += sym
            rest -= value
    return out


@dataclass(frozen=True)
class Generator:
    """One design generator ``letter = sign · word``.

    Attributes
    ----------
    letter : str
        The generated factor, e.g. ``"F"``.
    sign : int
        ``+1`` or ``-1``.
    word : str
        The base-factor word, e.g. ``"ABC"``.
    """

    letter: str
    sign: int
    word: str

    def text(self) -> str:
        """``"F=ABC"`` or ``"F=-ABC"``."""
        return f"{self.letter}={'-' if self.sign < 0 else ''}{self.word}"

    def value(self) -> str:
        """Right-hand side with sign, ``"ABC"`` or ``"-ABC"``."""
        return f"{'-' if self.sign < 0 else ''}{self.word}"


def check_factors(factors: Sequence[str] | str) -> tuple[str, ...]:
    """Validate factor labels: distinct single upper-case letters, not ``I``.

    Parameters
    ----------
    factors : sequence of str or str
        E.g. ``list("ABCDEFGH")`` or ``"ABCDEFGH"``.

    Returns
    -------
    tuple of str

    Raises
    ------
    DesignError
        If a label is not a single upper-case letter, is ``"I"`` (reserved for
        the identity in the defining relation), or is repeated.
    """
    if isinstance(factors, str):
        factors = list(factors)
    factors = tuple(factors)
    if len(factors) < 1:
        raise DesignError("a design needs at least one factor")
    for f in factors:
        if not isinstance(f, str) or not _LETTER.match(f):
            raise DesignError(f"factor label {f!r} is not allowed: labels are single upper-case letters A-Z (not I)")
        if f == "I":
            raise DesignError(
                "factor label 'I' is reserved for the identity of the defining relation; skip it (use ...H, J, K...)"
            )
    dup = sorted({f for f in factors if factors.count(f) > 1})
    if dup:
        raise DesignError(f"factor label(s) {', '.join(dup)} repeated in {''.join(factors)}")
    if len(factors) > 20:
        raise DesignError(f"{len(factors)} factors: at most 20 are supported")
    return factors


def _tokens(generators) -> list[tuple[str, str, str]]:
    """Normalise the accepted input forms to ``(original, lhs, rhs)`` strings."""
    if generators is None:
        return []
    if isinstance(generators, str):
        parts = [p for p in re.split(r"[,;\s]+", generators.strip()) if p != ""]
        if not parts:
            return []
        generators = parts
    out = []
    if isinstance(generators, Mapping):
        for key, val in generators.items():
            if not isinstance(key, str) or not isinstance(val, str):
                raise DesignError(f"generator {key!r}: {val!r} must map a letter to a word string, e.g. {{'F': 'ABC'}}")
            out.append((f"{key}={val}", key, val))
        return out
    if isinstance(generators, Iterable):
        for g in generators:
            if isinstance(g, tuple) and len(g) == 2:
                out.append((f"{g[0]}={g[1]}", str(g[0]), str(g[1])))
                continue
            if not isinstance(g, str):
                raise DesignError(f"generator {g!r} is not a string like 'F=ABC'")
            if g.strip() == "":
                raise DesignError("empty generator string; expected e.g. 'F=ABC'")
            if g.count("=") != 1:
                raise DesignError(
                    f"generator {g!r} must have the form 'F=ABC' (one generated letter, '=', a word of base letters)"
                )
            lhs, rhs = g.split("=")
            out.append((g, lhs, rhs))
        return out
    raise DesignError(
        f"generators must be a dict like {{'F': 'ABC'}}, a list like "
        f"['F=ABC'], or None; got {type(generators).__name__}"
    )


def _split_sign(part: str, original: str, factors: Sequence[str]) -> tuple[int, str]:
    part = part.strip().replace(" ", "")
    sign = 1
    while part[:1] in ("+", "-"):
        if part[0] == "-":
            sign = -sign
        part = part[1:]
    allowed = "".join(factors)
    if part == "":
        raise DesignError(f"generator {original!r} is incomplete: expected e.g. 'F=ABC' with letters from {allowed}")
    bad = [ch for ch in part if not _LETTER.match(ch)]
    if bad:
        if part.upper() != part and all(_LETTER.match(c.upper()) for c in part):
            raise DesignError(f"generator {original!r}: factor letters must be upper-case (allowed: {allowed})")
        raise DesignError(
            f"generator {original!r} contains {''.join(bad)!r}: only "
            f"upper-case factor letters {allowed} and an optional sign are "
            "allowed"
        )
    unknown = [ch for ch in part if ch not in factors]
    if unknown:
        raise DesignError(
            f"generator {original!r} uses unknown letter(s) {''.join(unknown)}; the factors are {allowed}"
        )
    return sign, part


def parse_generators(factors: Sequence[str], generators) -> list[Generator]:
    """Parse and validate generators for the given factors.

    Parameters
    ----------
    factors : sequence of str
        Validated factor labels (see :func:`check_factors`).
    generators : dict, list of str, str or None
        ``{"F": "ABC", "G": "-ABD"}``, ``["F=ABC", "-G=ABD"]``, ``"F=ABC, G=ABD"``
        or ``None``/empty for a full factorial.

    Returns
    -------
    list of Generator
        In factor order of the generated letters.

    Raises
    ------
    DesignError
        For an empty or malformed string, lower-case or other junk, an unknown
        letter, a generated letter used twice or generated from itself, a word
        shorter than two letters (a main effect aliased with another), a word
        using a generated (non-base) factor, or generators that together alias
        two main effects (a defining word of length <= 2).
    """
    tokens = _tokens(generators)
    seen: dict[str, str] = {}
    parsed: list[tuple[str, int, str]] = []
    for original, lhs, rhs in tokens:
        if original.strip() in ("", "="):
            raise DesignError("empty generator string; expected e.g. 'F=ABC'")
        ls, letter = _split_sign(lhs, original, factors)
        rs, word = _split_sign(rhs, original, factors)
        if len(letter) != 1:
            raise DesignError(
                f"generator {original!r}: the left-hand side must be one generated factor letter, not {letter!r}"
            )
        if letter in seen:
            raise DesignError(
                f"generator {original!r} repeats factor {letter}, already "
                f"generated by {seen[letter]!r}; each factor may have at "
                "most one generator"
            )
        dup = sorted({c for c in word if word.count(c) > 1})
        if dup:
            raise DesignError(
                f"generator {original!r} repeats letter(s) {''.join(dup)} in its word; each base factor may appear once"
            )
        if letter in word:
            raise DesignError(f"generator {original!r} defines {letter} in terms of itself")
        if len(word) < 2:
            raise DesignError(
                f"generator {original!r} would alias main effect {letter} "
                f"with main effect {word} (defining word of length 2); a "
                "generator word needs at least two base factors"
            )
        seen[letter] = original
        parsed.append((letter, ls * rs, word))
    generated = {p[0] for p in parsed}
    base = [f for f in factors if f not in generated]
    for letter, _, word in parsed:
        used = [c for c in word if c in generated]
        if used:
            raise DesignError(
                f"generator {seen[letter]!r} uses generated factor(s) {''.join(used)}; "
                f"generator words may only contain base factors {', '.join(base)} "
                f"(a factor cannot be both generated and used as a base factor)"
            )
    order = {f: i for i, f in enumerate(factors)}
    gens = [
        Generator(letter, sign, "".join(sorted(word, key=order.get)))
        for letter, sign, word in sorted(parsed, key=lambda p: order[p[0]])
    ]
    # words of the defining relation must have length >= 3
    for subset, (sign, mask) in defining_group(factors, gens, with_subsets=True):
        if word_length(mask) <= 2:
            names = ", ".join(repr(seen[g.letter]) for g in subset)
            w = word_str(mask, factors)
            mains = " and ".join(letters_of(mask, factors))
            raise DesignError(
                f"inconsistent generators {names}: together they give the defining word "
                f"{w} of length {len(w)}, i.e. main effects {mains} would be aliased; "
                "choose generator words that are different (independent) products of "
                "the base factors"
            )
    return gens


def defining_group(factors: Sequence[str], gens: Sequence[Generator], with_subsets: bool = False):
    """All ``2^p - 1`` signed words of the defining relation.

    Parameters
    ----------
    factors : sequence of str
        Factor labels.
    gens : sequence of Generator
        Generators.
    with_subsets : bool, optional
        If true yield ``(subset_of_generators, (sign, mask))`` instead.

    Returns
    -------
    list
        ``(sign, mask)`` pairs (or pairs with the generator subset), in subset
        order (``g1, g2, g1g2, g3, ...``).
    """
    basic = []
    for g in gens:
        basic.append((g.sign, mask_of(g.word + g.letter, factors)))
    out = []
    p = len(gens)
    for code in range(1, 2**p):
        sign, mask, subset = 1, 0, []
        for j in range(p):
            if code >> j & 1:
                sign *= basic[j][0]
                mask ^= basic[j][1]
                subset.append(gens[j])
        out.append((subset, (sign, mask)) if with_subsets else (sign, mask))
    return out


def generators_from_group(factors: Sequence[str], words: Sequence[tuple[int, int]]) -> list[Generator]:
    """Generators (with base factors first) spanning a given defining group.

    Gauss-Jordan elimination over GF(2) with pivots on the last factors, so the
    generated factors are the latest letters and every generator word contains
    base factors only.

    Parameters
    ----------
    factors : sequence of str
        Factor labels.
    words : sequence of (sign, mask)
        Signed words spanning the group (may be redundant).

    Returns
    -------
    list of Generator
    """
    rows = [list(w) for w in words]
    pivots: dict[int, list[int]] = {}
    for bit in reversed(range(len(factors))):
        pick = None
        for r in rows:
            if r[1] >> bit & 1 and id(r) not in {id(v) for v in pivots.values()}:
                pick = r
                break
        if pick is None:
            continue
        pivots[bit] = pick
        for r in rows:
            if r is not pick and r[1] >> bit & 1:
                r[0] *= pick[0]
                r[1] ^= pick[1]
    gens = []
    for bit in sorted(pivots):
        sign, mask = pivots[bit]
        word = word_str(mask & ~(1 << bit), factors)
        gens.append(Generator(factors[bit], sign, word))
    return gens


# ----------------------------------------------------------------------------
# maximum resolution of a regular 2^(k-p) design
# ----------------------------------------------------------------------------


def _griesmer_max(k: int, p: int) -> int:
    """Largest d with sum_{i<p} ceil(d/2^i) <= k (Griesmer bound on the dual code)."""
    d = 1
    while sum(-(-(d + 1) // 2**i) for i in range(p)) <= k:
        d += 1
    return d


def _exists(k: int, n: int, r: int, budget: list[int]) -> bool | None:
    """Is there a regular design with k factors in 2^n runs and resolution >= r?

    Factor columns are distinct non-zero vectors of GF(2)^n; the base factors
    are the unit vectors.  Resolution >= r means no r-1 or fewer columns sum
    to zero, i.e. every new column avoids the set of sums of at most r-2
    existing columns.  Depth-first search over increasing candidates;
    returns ``None`` if the node budget runs out.
    """
    p = k - n
    units = [1 << i for i in range(n)]
    # sums[j] = set of XORs of at most j distinct columns (j = 0..r-2)
    sums = [{0} for _ in range(max(r - 2, 0) + 1)]
    for u in units:
        sums = _add_column(sums, u, r)
    candidates = [v for v in range(1, 2**n) if v.bit_count() >= 2]

    def search(start: int, sums: list[set[int]], left: int) -> bool | None:
        if left == 0:
            return True
        budget[0] -= 1
        if budget[0] < 0:
            return None
        forbidden = sums[-1]
        inconclusive = False
        for idx in range(start, len(candidates) - left + 1):
            v = candidates[idx]
            if v in forbidden:
                continue
            res = search(idx + 1, _add_column(sums, v, r), left - 1)
            if res:
                return True
            if res is None:
                inconclusive = True
                if budget[0] < 0:
                    return None
        return None if inconclusive else False

    return search(0, sums, p)


def _add_column(sums: list[set[int]], v: int, r: int) -> list[set[int]]:
    """Update 'sums of at most j columns' sets (j <= r-2) with a new column v."""
    new = [set(sums[0])]
    for j in range(1, len(sums)):
        new.append(sums[j] | {x ^ v for x in sums[j - 1]})
    return new


def max_resolution(k: int, p: int, budget: int = 200_000) -> tuple[int | None, bool]:
    """Largest resolution of a regular two-level 2^(k-p) design.

    Parameters
    ----------
    k : int
        Number of factors.
    p : int
        Number of generators (fraction 1/2^p).
    budget : int, optional
        Node budget of the exhaustive search.

    Returns
    -------
    (int or None, bool)
        ``(resolution, exact)``.  ``None`` resolution means full factorial
        (``p = 0``, no defining words); ``0`` means no design exists
        (``k > 2^(k-p) - 1``).  ``exact`` is false when the search ran out of
        budget and the value is only the upper bound (Griesmer bound, and
        ``k <= N/2`` for resolution IV).
    """
    n = k - p
    if p == 0:
        return None, True
    if n < 1 or k > 2**n - 1:
        return 0, True
    upper = min(k, _griesmer_max(k, p))
    if k > 2 ** (n - 1):
        upper = min(upper, 3)
    box = [budget]
    for r in range(upper, 2, -1):
        res = _exists(k, n, r, box)
        if res:
            return r, True
        if res is None:
            return upper, False
    return 3, True
