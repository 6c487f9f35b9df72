"""Exceptions raised for bad input, each naming the key, the value and what is allowed."""


class ModelError(ValueError):
    """A track model or model file is invalid (unknown rail, negative stiffness, ...)."""
