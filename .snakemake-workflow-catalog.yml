# Metadata for the Snakemake workflow catalog
usage:
  mandatory-flags:
    desc: >-
      None: the default profile (profiles/default) sets the cores. Install the package first with
      `pip install -e ".[test]"`; the workflow imports it. With `--sdm conda` the rules run in
      workflow/envs/railtrack.yaml, with this checkout's package installed into it.
    flags: ""
  software-stack-deployment:
    conda: true
    apptainer: false
    apptainer+conda: false
  report: true
