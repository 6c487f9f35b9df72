"""The design study and its opt-in targets, from the workflow configuration to tables."""
