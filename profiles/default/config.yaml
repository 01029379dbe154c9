# Loaded automatically by `snakemake` run from the repository root (workflow profile).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
keep-going: false
# Our jobs are short and many; the greedy scheduler picks the next ones in milliseconds, where
# the ILP solver spends a noticeable share of a 2-core run deciding.
scheduler: greedy
# While jobs run, Snakemake plans again every time span of this rate limit, whether or not a job
# has finished; at its default (100/1s) that re-planning alone took about a sixth of a core on
# the test DAG. Every 3 s it costs a third as much, and still limits nothing of ours; the price is
# up to 3 s after the last job, waiting for the last planning timer (benchmarks/bench_scheduler.py).
max-jobs-per-timespan: 100/3s
