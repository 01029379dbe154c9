# Loaded automatically by `snakemake` run from the repository root (workflow profile).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
keep-going: false
