# SLURM cluster profile (needs `pip install -e ".[slurm]"`, i.e. snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm --configfile my_big_study.yaml
# docs/cluster.md has the steps. Edit this file rather than passing --default-resources on the
# command line: that option replaces the whole default-resources block below, not single keys.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
retries: 1
# How the plugin asks for job states. It uses sacct whenever the binary exists; on a cluster without
# an accounting database (sacct: "Slurm accounting storage is disabled") it then loses every job and
# waits forever. There, uncomment the next line (squeue needs MinJobAge >= 120 s in slurm.conf) or
# pass --slurm-status-command squeue.
# slurm-status-command: squeue
default-resources:
  # the partition to submit to (`sinfo -s` lists them)
  slurm_partition: "compute"
  # the account to charge: set it to one of yours (`sacctmgr -n show assoc user=$USER format=account`
  # or `sshare -U`). Left out, the plugin guesses from your recent jobs through sacct and otherwise
  # submits without -A, which clusters that require an account reject.
  # slurm_account: "my_project"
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
# Environment: sbatch passes the submitting shell's environment to the jobs, so a variable exported
# before `snakemake` (e.g. HDF5_USE_FILE_LOCKING=FALSE on file systems without POSIX locks) reaches them.
