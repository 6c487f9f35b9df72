"""The model specification: every input key with unit, default and check, and the catalogues."""
