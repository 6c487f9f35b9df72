"""The moving-load dynamics: modes, contact, irregularity, the interaction solvers, guards and stresses."""
