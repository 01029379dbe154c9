"""Draw one figure and its CSV from aggregate tables (uavmaneuver.steps.figure_step)."""
from uavmaneuver.report_steps import figure_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p = snakemake.params
figure_step(p.kind, p.tables, p.options, dict(snakemake.output.items()))
