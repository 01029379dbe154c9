"""Build one scenario (uavmaneuver.steps.scenario_step)."""
from uavmaneuver.simulation_steps import scenario_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p = snakemake.params
scenario_step(p.section, p.horizon, p.root_seed, snakemake.wildcards.scenario, snakemake.output[0])
