"""The design study and its opt-in targets, from the workflow configuration to tables.

One module per target, each lined up with its rule file in ``workflow/rules/``:
``models`` (config -> design -> one model per run; ``common.smk``), ``design_study`` (design
tables, responses, analysis; ``design.smk``, ``simulate.smk``, ``analyse.smk``), ``speed_sweep``,
``alias_check``, ``followup`` and ``solver_check`` (the opt-in targets of the same names), ``findings`` and
``report`` (the findings page and the verification summary; the HTML page: ``railtrack.io.markdown``).
"""
