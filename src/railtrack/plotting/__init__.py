"""Figures (matplotlib); nothing here is imported by the physics."""
