"""Write the report's generated LaTeX inputs (uavmaneuver.steps.paper_inputs_step)."""
from uavmaneuver.report_steps import paper_inputs_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
i, p = snakemake.input, snakemake.params
paper_inputs_step(i.claims, i.scenario, i.duration, i.regret, p.config, len(i.figures), p.figures_dir,
                  dict(snakemake.output.items()))
