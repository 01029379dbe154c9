"""Build one sensitivity-study table (uavmaneuver.steps.study_step)."""
from uavmaneuver.report_steps import study_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p = snakemake.params
study_step(snakemake.wildcards.study, p.groups, p.parameter, p.values_cd, snakemake.output[0])
