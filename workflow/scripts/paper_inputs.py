"""Write the report's generated LaTeX inputs (uavmaneuver.steps.paper_inputs_step)."""
from uavmaneuver.steps import log_to, paper_inputs_step

log_to(snakemake.log[0])
i, p = snakemake.input, snakemake.params
paper_inputs_step(i.claims, i.scenario, i.duration, i.regret, p.config, len(i.figures), p.figures_dir,
                  dict(snakemake.output.items()))
