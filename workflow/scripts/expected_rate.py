"""Expected rate of every (slot, cell) for the clairvoyant references (uavmaneuver.steps.expected_step)."""
from uavmaneuver.simulation_steps import expected_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p = snakemake.params
expected_step(snakemake.input.scenario, p.channel, p.mc_samples, p.root_seed, snakemake.wildcards.scenario,
              snakemake.output[0])
