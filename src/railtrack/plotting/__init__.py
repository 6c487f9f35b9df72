"""Figures (matplotlib, PNG); nothing here is imported by the physics.

``histories`` draws one run, ``effects`` the design study, ``speed``, ``alias_check`` and
``followup`` the opt-in targets of the same names, ``receptance`` the exact-vs-FE track
receptance; ``style`` holds what they share.
"""
