# The software of every rule (`snakemake --sdm conda`): Python 3.11 with railtrack's dependencies at the
# versions of requirements-lock.txt (tests/workflow/test_workflow_lint.py keeps them equal); the
# railtrack package of this checkout is installed into it by railtrack.post-deploy.sh beside this file.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - pandas==3.1.2
      - xarray==2026.9.0
      - netCDF4==1.7.5.1.post1
      - matplotlib==3.11.2
      - PyYAML==6.0.5
      - jsonschema==4.26.0
      - threadpoolctl==3.8.0
