# Loaded automatically by `snakemake` run from the repository root (workflow profile).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
keep-going: false
# Our jobs are short and many; the greedy scheduler picks the next ones in milliseconds, where
# the ILP solver spends a noticeable share of a 2-core run deciding.
scheduler: greedy
