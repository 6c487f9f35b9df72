"""Exception raised for impossible or badly specified designs."""

__all__ = ["DesignError"]


class DesignError(ValueError):
    """A two-level design is impossible or badly specified.

    The message names the offending generator (or request) and says what is
    allowed, e.g. ``"generator 'G=ABF' uses generated factor F; generator
    words may only contain base factors A, B, C, D, E"``.
    """
