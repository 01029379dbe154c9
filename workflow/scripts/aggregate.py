"""Build one tidy table from runs (uavmaneuver.steps.aggregate_step)."""
from uavmaneuver.report_steps import aggregate_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
aggregate_step(snakemake.wildcards.table, snakemake.params.runs, snakemake.params.options, snakemake.output[0])
