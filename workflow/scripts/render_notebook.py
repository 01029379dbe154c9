"""Execute one notebook and render it to HTML (uavmaneuver.steps.notebook_step)."""
from uavmaneuver.report_steps import notebook_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
notebook_step(snakemake.input.notebook, snakemake.output.html, ".", snakemake.params.timeout_s)
