# Profile used by tests/test_slurm.py against the throw-away one-node cluster
# that tests/slurm/cluster.py starts on 127.0.0.1.  It mirrors
# profiles/slurm/config.yaml, with resources shrunk to fit that node and
# polling made fast so the test finishes quickly.
executor: slurm
jobs: 4

default-resources:
  slurm_partition: "debug"   # the only partition of the test cluster
  runtime: 30                # minutes
  mem_mb: 500
  cpus_per_task: 1

# Same rules as the user profile, but small enough that two jobs fit on a
# two-core node side by side.
set-resources:
  simulate:
    mem_mb: 1000
    runtime: 60
  pretrain:
    mem_mb: 1000
    runtime: 60
  scenario:
    mem_mb: 1000
    runtime: 60
  expected_rate:
    mem_mb: 1000
    runtime: 60

# Outputs are on the local disk, so this only bounds how long Snakemake
# waits before it reports a missing output; generous, for a loaded machine.
latency-wait: 60
retries: 0
printshellcmds: true
rerun-incomplete: true

# There is no accounting database on the test cluster, so sacct cannot
# report job states; ask squeue instead (slurm.conf keeps finished jobs
# visible for MinJobAge=600 s).
slurm-status-command: squeue
slurm-status-attempts: 5
# A job whose launch fails should fail the run at once instead of being
# requeued (and held) by SLURM.
slurm-no-requeue: true
# Poll quickly: jobs of the test configuration take seconds, not hours.
slurm-init-seconds-before-status-checks: 2
seconds-between-status-checks: 2
# Keep the per-job SLURM logs: the test uses them as evidence that jobs
# really went through the scheduler.
slurm-keep-successful-logs: true
