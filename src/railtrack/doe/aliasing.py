"""Alias classes of a regular two-level design.

Two effect words are aliased when their ±1 columns in the design are equal up
to sign, i.e. when their product is a word of the defining relation.  The
``2^k - 1`` non-identity effects of ``k`` factors fall into ``N - 1`` alias
classes of size ``2^p`` (``N = 2^(k-p)`` runs) plus the class of the mean,
which holds the defining words themselves.  Each class is one estimable
contrast.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from .words import signed_word_str, word_length, word_sort_key

__all__ = ["AliasClass", "alias_classes"]


@dataclass(frozen=True)
class AliasClass:
    """One alias class (one estimable contrast).

    Attributes
    ----------
    members : tuple of (int, int)
        ``(sign, mask)`` pairs sorted by order then factor position; the first
        member (the *leader*, lowest order) has sign ``+1`` and the signs of
        the others are relative to it (``AB = -CF`` means column CF = -column AB).
    factors : tuple of str
        Factor labels the masks refer to.
    """

    members: tuple[tuple[int, int], ...]
    factors: tuple[str, ...]

    @property
    def leader(self) -> int:
        """Mask of the lowest-order member."""
        return self.members[0][1]

    @property
    def order(self) -> int:
        """Order (word length) of the leader."""
        return word_length(self.leader)

    @property
    def kind(self) -> str:
        """``"main"``, ``"2fi chain"`` or ``"higher-order"`` (by the leader's order)."""
        return {1: "main", 2: "2fi chain"}.get(self.order, "higher-order")

    def words(self, max_order: int | None = None, min_order: int = 1) -> list[str]:
        """Signed member words (strings) with ``min_order <= order <= max_order``."""
        out = []
        for sign, mask in self.members:
            L = word_length(mask)
            if L >= min_order and (max_order is None or L <= max_order):
                out.append(signed_word_str(sign, mask, self.factors))
        return out

    @property
    def two_factor_words(self) -> list[str]:
        """Signed 2fi members."""
        return self.words(max_order=2, min_order=2)

    @property
    def term(self) -> str:
        """Label of the contrast.

        The main-effect letter for a main effect; the 2fi chain joined by
        ``"="`` (``"AB=CF=DG"``) for a 2fi class; the leader word (lowest
        order, first in factor order) for a higher-order class.
        """
        if self.kind == "main":
            return self.words(max_order=1)[0]
        if self.kind == "2fi chain":
            return "=".join(self.two_factor_words)
        return signed_word_str(1, self.leader, self.factors)

    @property
    def aliases(self) -> str:
        """Alias string: main effect with its aliases up to 3fis (``"A=BCF=BDG"``);
        the chain for a 2fi class; all members of the leader's order otherwise."""
        if self.kind == "main":
            return "=".join(self.words(max_order=3))
        if self.kind == "2fi chain":
            return "=".join(self.two_factor_words)
        return "=".join(self.words(max_order=self.order, min_order=self.order))


def alias_classes(factors: Sequence[str], words: Sequence[tuple[int, int]]) -> list[AliasClass]:
    """All alias classes except that of the mean.

    Parameters
    ----------
    factors : sequence of str
        Factor labels (``k`` of them).
    words : sequence of (sign, mask)
        The ``2^p - 1`` signed words of the defining relation.

    Returns
    -------
    list of AliasClass
        ``2^(k-p) - 1`` classes, ordered main effects first (factor order),
        then 2fi classes (by leader), then higher-order classes (by leader).
    """
    factors = tuple(factors)
    k = len(factors)
    group = [(1, 0)] + list(words)
    done = {m for _, m in words}
    classes = []
    for mask in sorted(range(1, 2**k), key=word_sort_key):
        if mask in done:
            continue
        members = sorted(((s, mask ^ w) for s, w in group), key=lambda sm: word_sort_key(sm[1]))
        lead_sign = members[0][0]
        members = tuple((s * lead_sign, m) for s, m in members)
        for _, m in members:
            done.add(m)
        classes.append(AliasClass(members, factors))
    return classes
