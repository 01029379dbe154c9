# Run the uavmaneuver pipeline on a SLURM cluster.
#
#   snakemake --workflow-profile profiles/slurm                # full run
#   snakemake --workflow-profile profiles/slurm --configfile config/test.yaml
#
# (`--profile profiles/slurm` works as well.)  Nothing in the workflow has to
# change: every rule is submitted with `sbatch`, except the cheap aggregation,
# figure and report rules, which the workflow marks `localrule: True` and
# which therefore run on the submitting (login) node.
#
# Requirements: `pip install "uavmaneuver[pipeline,slurm]"` (this pulls in
# snakemake-executor-plugin-slurm) in an environment that is visible from the
# compute nodes, i.e. on a shared file system, and the project checked out on
# a shared file system too.  Start Snakemake from the login node, not from
# inside a SLURM job.
#
# BEFORE THE FIRST RUN, adapt `slurm_partition` and `slurm_account` below to
# your site (`sinfo -s` lists partitions, `sacctmgr show assoc user=$USER`
# your accounts).  YAML cannot read environment variables, so either edit this
# file or override the values on the command line, e.g.
#
#   snakemake --workflow-profile profiles/slurm \
#       --default-resources slurm_partition=compute slurm_account=proj123
#
# Note that a `--default-resources` given on the command line replaces the
# whole `default-resources` block below, so repeat `runtime` and `mem_mb`
# there if you need other values than Snakemake's built-in defaults.  Delete
# the `slurm_account` line if your cluster has no accounts; the plugin then
# tries to guess one from `sacct` and otherwise submits without `-A`.

executor: slurm

# Maximum number of SLURM jobs queued or running at the same time.
jobs: 50

# Resources of every submitted job unless a rule or `set-resources` says
# otherwise.  `runtime` is the wall-clock limit in minutes (`sbatch -t`),
# `mem_mb` the memory per job in MB (`sbatch --mem`).
default-resources:
  slurm_partition: "CHANGE_ME_partition"
  slurm_account: "CHANGE_ME_account"
  runtime: 15
  mem_mb: 1000
  cpus_per_task: 1

# The compute-heavy rules: simulation of a seed batch, Q-learning pre-training,
# scenario (LoS flags), expected rates and batches of generated cities.  On the default config none needs
# more than a few hundred MB or a minute (see benchmarks/<rule>/*.tsv of a
# local run); raise these for much longer horizons or larger grids, or if
# jobs hit TIMEOUT or OUT_OF_MEMORY (see .snakemake/slurm_logs/).  With many
# seeds, raise the config key `seeds_per_job` (e.g. --config seeds_per_job=1024)
# so that each job does tens of seconds of work rather than queueing overhead.
set-resources:
  simulate:
    mem_mb: 2000
    runtime: 30
  pretrain:
    mem_mb: 2000
    runtime: 30
  scenario:
    mem_mb: 2000
    runtime: 30
  expected_rate:
    mem_mb: 2000
    runtime: 30
  city_batch:              # cities_per_job cities, every policy: about 2 s of CPU per city
    mem_mb: 2000
    runtime: 30

# Seconds to wait for output files to appear on the shared file system after
# a job ends (NFS/Lustre attribute caching can delay them).
latency-wait: 60
# A failed job is a bug to look at, not something to paper over.
retries: 0
printshellcmds: true
rerun-incomplete: true

# Job states are taken from `sacct` when the cluster has an accounting
# database (the usual case).  On clusters without one, uncomment the line
# below; squeue only remembers finished jobs for `MinJobAge` seconds
# (`scontrol show config | grep MinJobAge`), which must be at least three
# times `slurm-init-seconds-before-status-checks` (default 40 s), otherwise
# the plugin falls back to sacct.
# slurm-status-command: squeue

# Per-job SLURM logs go to .snakemake/slurm_logs/; failed jobs keep theirs.
# Uncomment to also keep the logs of successful jobs:
# slurm-keep-successful-logs: true
