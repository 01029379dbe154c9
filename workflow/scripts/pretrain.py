"""Pre-train an enhanced learner's Q-table on an expert model (uavmaneuver.steps.pretrain_step)."""
from uavmaneuver.simulation_steps import pretrain_step
from uavmaneuver.steps import log_to

log_to(snakemake.log[0])
p, w = snakemake.params, snakemake.wildcards
pretrain_step(snakemake.input.scenario, p.channel, p.expert, p.learning, p.pretrain, p.root_seed, w.scenario,
              w.expert, w.lset, snakemake.output[0])
