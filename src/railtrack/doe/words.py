"""Effect words of two-level designs as bit masks.

An *effect word* such as ``"ABCF"`` is the product of the ±1 columns of the
factors it names.  Internally a word is an ``int`` bit mask over the ordered
factor labels (bit ``i`` set means factor ``factors[i]`` is in the word), so
the product of two words is the bitwise XOR of their masks (``A·A = I``).
A signed word is a pair ``(sign, mask)`` with ``sign`` in ``{+1, -1}``.

This module only converts between masks and strings; it knows nothing about
designs.
"""

from __future__ import annotations

from typing import Sequence

__all__ = [
    "word_length",
    "mask_of",
    "word_str",
    "signed_word_str",
    "word_sort_key",
    "letters_of",
]


def word_length(mask: int) -> int:
    """Number of factors in a word (its order).

    Parameters
    ----------
    mask : int
        Bit mask of the word.

    Returns
    -------
    int
        Number of set bits.
    """
    return int(mask).bit_count()


def letters_of(mask: int, factors: Sequence[str]) -> list[str]:
    """Factor letters contained in ``mask``, in factor order.

    Parameters
    ----------
    mask : int
        Bit mask of the word.
    factors : sequence of str
        Ordered factor labels.

    Returns
    -------
    list of str
    """
    return [f for i, f in enumerate(factors) if mask >> i & 1]


def word_str(mask: int, factors: Sequence[str]) -> str:
    """String form of an (unsigned) word, letters in factor order.

    Parameters
    ----------
    mask : int
        Bit mask; ``0`` is the identity and is written ``"I"``.
    factors : sequence of str
        Ordered factor labels.

    Returns
    -------
    str
        E.g. ``"ABCF"``.
    """
    if mask == 0:
        return "I"
    return "".join(letters_of(mask, factors))


def signed_word_str(sign: int, mask: int, factors: Sequence[str]) -> str:
    """String form of a signed word: ``"ABCF"`` or ``"-ABCF"``.

    Parameters
    ----------
    sign : int
        ``+1`` or ``-1``.
    mask : int
        Bit mask of the word.
    factors : sequence of str
        Ordered factor labels.

    Returns
    -------
    str
    """
    return ("-" if sign < 0 else "") + word_str(mask, factors)


def word_sort_key(mask: int) -> tuple[int, tuple[int, ...]]:
    """Sort key: by order (length) first, then by factor positions.

    With factors ``A..H`` this gives ``A < B < ... < AB < AC < ... < ABC``.

    Parameters
    ----------
    mask : int
        Bit mask of the word.

    Returns
    -------
    tuple
        ``(length, positions)``.
    """
    positions = tuple(i for i in range(mask.bit_length()) if mask >> i & 1)
    return (len(positions), positions)


def mask_of(word: str, factors: Sequence[str]) -> int:
    """Bit mask of a word string made of factor letters.

    Parameters
    ----------
    word : str
        Letters, e.g. ``"ABC"``; each must be a factor label, none repeated.
    factors : sequence of str
        Ordered factor labels.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        If a letter is unknown or repeated.
    """
    index = {f: i for i, f in enumerate(factors)}
    mask = 0
    for ch in word:
        if ch not in index:
            raise ValueError(f"unknown factor letter {ch!r} in word {word!r}; factors are {''.join(factors)}")
        bit = 1 << index[ch]
        if mask & bit:
            raise ValueError(f"letter {ch!r} repeated in word {word!r}")
        mask |= bit
    return mask
