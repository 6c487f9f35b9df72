# SLURM cluster profile (needs `pip install -e ".[slurm]"`, i.e. snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --configfile my_big_study.yaml
# Adjust the partition and account to your cluster.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
retries: 1
default-resources:
  slurm_partition: "compute"
  slurm_account: ""
  runtime: 10          # minutes
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  simulate:
    runtime: 15
    mem_mb: 2000
  analyse:
    runtime: 10
    mem_mb: 2000
  figures:
    runtime: 10
    mem_mb: 2000
envvars:
  - HDF5_USE_FILE_LOCKING
