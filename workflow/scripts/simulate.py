"""Run one policy for one seed batch (uavmaneuver.steps.simulate_step)."""
from uavmaneuver.simulation_steps import simulate_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
inputs = {k: v for k, v in snakemake.input.items() if k in ("scenario", "q0", "expected")}
simulate_step(inputs, w.policy, p.seeds, p.channel, p.learning, p.expert, p.root_seed, w.scenario, p.chunk_slots,
              snakemake.output[0])
