# Metadata for the Snakemake workflow catalog
usage:
  mandatory-flags:
    desc: >-
      None: the default profile (profiles/default) sets the cores. Install the package first with
      `pip install -e ".[test]"`; the workflow imports it.
    flags: ""
  software-stack-deployment:
    conda: false
    apptainer: false
    apptainer+conda: false
  report: true
