"""The track structure: beam elements, the finite-element assembly and the exact dynamic-stiffness track."""
